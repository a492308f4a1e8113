/* plot_internal.h: what the library's own PLplot users share beyond include/hddyn/plot.h.
 *
 * PLplot keeps process-wide stream tables and a current stream, so two threads must not draw
 * at once. The one lock that serialises the library's drawing (src/plot/plot.c and
 * src/fe/write_plot.c) is private: a host program that also calls PLplot on its own threads
 * must not do so while a hddyn call writes plots (docs/api.md, "Process-wide state"). */
#ifndef HDDYN_PLOT_INTERNAL_H
#define HDDYN_PLOT_INTERNAL_H

/* Take and release the library's PLplot lock, around everything from plmkstrm to plend1. */
void plot_lock_take(void);
void plot_lock_release(void);

#endif
