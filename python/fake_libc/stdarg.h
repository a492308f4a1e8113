/* python/fake_libc: va_list is only used by functions _build.py leaves out */
