"""api_rules.py INCLUDE_DIR: checks the rules of docs/api.md that can be read off the public
headers (include/hddyn/*.h); prints one line per violation and exits 1 if there is any.
Run by tests/cli/public_headers.sh on the real headers, and on planted bad headers to show
that each rule fails when broken.

Rules (docs/api.md "The rules every public header follows"):
  names     every function and type is hdd_*, every macro HDD_* (the include guard HDDYN_*_H);
            no third-party header is included (only the C library's and hddyn/*.h)
  create    every hdd_X_create (and _create_*) returns int and has void hdd_X_free(hdd_X *) in
            the same header
  out       every object handed out through a non-const `hdd_T **` parameter has a
            void hdd_T_free(hdd_T *) in the public headers; the two documented exceptions are
            arrays of plain structs (the parameter followed by its `size_t *` count, freed with
            hdd_mem_free through the context's allocator) and a `_open` object with its `_close` (the journal: closing syncs, and
            can fail)
  free      every hdd_X_free returns void and takes one hdd_X * (or const hdd_X *); hdd_mem_free
            (core.h: a block through an allocator, docs/api.md "Memory") is not an object's _free
  cancel    every parameter or field named cancel is `const volatile hdd_cancel_flag *`, and
            every hdd_*_job_run takes one as its second parameter, right after the job (no
            exception; no hdd_*_set_cancel on a job: the flag goes to the run)
  private   no struct field is marked private (a trailing or leading underscore, or a name
            such as priv, internal_, reserved): what is private belongs behind an opaque type
"""
import glob
import os
import re
import sys

C_HEADERS = {"stddef.h", "stdio.h", "stdint.h", "stdbool.h", "stdarg.h", "signal.h", "complex.h", "stdlib.h",
             "string.h", "math.h", "limits.h", "float.h"}


def strip_comments(s):
    s = re.sub(r"/\*.*?\*/", lambda m: "\n" * m.group(0).count("\n"), s, flags=re.S)
    return re.sub(r"//[^\n]*", "", s)


def declarations(code):
    """Top-level declarations (text up to ';' at brace depth 0, preprocessor lines dropped)."""
    code = "\n".join(l for l in code.split("\n") if not l.lstrip().startswith("#"))
    code = re.sub(r'extern\s+"C"\s*\{', "", code)
    out, depth, cur = [], 0, []
    for ch in code:
        cur.append(ch)
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth = max(depth - 1, 0)
        elif ch == ";" and depth == 0:
            out.append(" ".join("".join(cur).split()))
            cur = []
    return out


PROTO = re.compile(r"^(?:extern\s+)?(?P<ret>[\w\s\*]*?[\w\*])\s*\b(?P<name>\w+)\s*\((?P<args>.*)\)\s*"
                   r"(?:__attribute__\s*\(\(.*\)\))?\s*;$")


def split_args(args):
    out, depth, cur = [], 0, ""
    for ch in args:
        if ch == "(":
            depth += 1
        elif ch == ")":
            depth -= 1
        if ch == "," and depth == 0:
            out.append(cur.strip())
            cur = ""
        else:
            cur += ch
    if cur.strip():
        out.append(cur.strip())
    return out


def check(inc):
    bad = []
    headers = sorted(glob.glob(os.path.join(inc, "hddyn", "*.h")))
    if not headers:
        return ["no headers under %s/hddyn" % inc]
    per = {}
    for h in headers:
        raw = open(h).read()
        per[h] = (raw, strip_comments(raw))
    frees = {}  # type -> header
    protos = []
    for h, (raw, code) in per.items():
        n = os.path.basename(h)
        for m in re.finditer(r"^\s*#\s*include\s*([<\"])([^>\"]+)[>\"]", code, re.M):
            inc_name = m.group(2)
            if not (inc_name in C_HEADERS and m.group(1) == "<") and not inc_name.startswith("hddyn/"):
                bad.append(f"{n}: includes {inc_name}, which is not the C library's nor hddyn's (names)")
        for m in re.finditer(r"^\s*#\s*define\s+(\w+)", code, re.M):
            name = m.group(1)
            if not name.startswith("HDD_") and not re.fullmatch(r"HDDYN_\w+_H", name):
                bad.append(f"{n}: macro {name} is not HDD_* (names)")
        for d in declarations(code):
            t = re.match(r"^typedef\s+.*?\b(\w+)\s*(?:\[[^]]*\])?;$", d)
            if t:
                fp = re.match(r"^typedef\s+[\w\s\*]+\(\s*\*\s*(\w+)\s*\)", d)
                tname = fp.group(1) if fp else t.group(1)
                if not tname.startswith("hdd_"):
                    bad.append(f"{n}: type {tname} is not hdd_* (names)")
            if d.startswith("typedef"):
                body = re.search(r"\{(.*)\}", d)
                if body and re.match(r"^typedef\s+struct", d):
                    for field in body.group(1).split(";"):
                        f = field.strip()
                        if not f or "(" in f:
                            continue
                        for decl in f.split(","):
                            fm = re.search(r"(\w+)\s*(?:\[[^]]*\])*\s*$", decl.strip())
                            if not fm:
                                continue
                            fname = fm.group(1)
                            if (fname.endswith("_") or fname.startswith("_") or fname in ("priv", "private", "internal")
                                    or fname.startswith("reserved")):
                                bad.append(f"{n}: field {fname} of {tname} is marked private (private)")
                        if re.search(r"\bcancel\b", f) and not re.search(
                                r"const\s+volatile\s+hdd_cancel_flag\s*\*\s*cancel\b", f):
                            bad.append(f"{n}: field '{f}' of {tname}: cancel must be const volatile hdd_cancel_flag * (cancel)")
                continue
            if d.startswith("struct") or d.startswith("enum") or d.startswith("union"):
                continue
            p = PROTO.match(d)
            if not p or p.group("name") in ("if", "while"):
                continue
            ret, name, args = p.group("ret"), p.group("name"), split_args(p.group("args"))
            if ret.strip() in ("typedef",) or "typedef" in ret:
                continue
            if not name.startswith("hdd_"):
                bad.append(f"{n}: function {name} is not hdd_* (names)")
            protos.append((n, ret.strip(), name, args))
            fm = re.fullmatch(r"(hdd_\w+)_free", name)
            if fm and name != "hdd_mem_free":  # the allocator's free of a block (core.h), not an object's
                frees[fm.group(1)] = n
                if ret.strip() != "void" or len(args) != 1 or not re.fullmatch(
                        r"(const\s+)?(struct\s+)?%s\s*\*\s*\w*" % fm.group(1), args[0]):
                    bad.append(f"{n}: {name} must be void {name}({fm.group(1)} *) (free)")
    for n, ret, name, args in protos:
        for i, a in enumerate(args):
            if re.search(r"\bcancel\b", a) and not re.fullmatch(r"const\s+volatile\s+hdd_cancel_flag\s*\*\s*cancel", a):
                bad.append(f"{n}: {name}: parameter '{a}': cancel must be const volatile hdd_cancel_flag * (cancel)")
            m = re.match(r"^(const\s+)?(struct\s+)?(hdd_\w+)\s*\*\s*\*\s*\w*$", a)
            if not m or m.group(1):
                continue
            t = m.group(3)
            if t in frees:
                continue
            if i + 1 < len(args) and re.match(r"^size_t\s*\*", args[i + 1]):
                continue  # an array of plain structs and its count (hdd_mem_free)
            if name == t + "_open" and any(q[2] == t + "_close" for q in protos):
                continue
            bad.append(f"{n}: {name} hands out a {t} (parameter '{a}'), which has no {t}_free (out)")
        cm = re.fullmatch(r"(hdd_\w+?)_create(?:_\w+)?", name)
        if cm:
            base = cm.group(1)
            if ret != "int":
                bad.append(f"{n}: {name} must return int (a status) (create)")
            if base not in frees:
                bad.append(f"{n}: {name} has no {base}_free (create)")
            elif frees[base] != n:
                bad.append(f"{n}: {name} has its {base}_free in {frees[base]}, not in the same header (create)")
        jm = re.fullmatch(r"(hdd_\w+_job)_run", name)
        if jm and not (len(args) >= 2 and re.fullmatch(r"const\s+volatile\s+hdd_cancel_flag\s*\*\s*\w+", args[1])):
            bad.append(f"{n}: {name} takes no cancel flag after the job (cancel)")
        if re.fullmatch(r"hdd_\w+_job_set_cancel", name):
            bad.append(f"{n}: {name}: a job's cancel flag is a parameter of its _run, not set before (cancel)")
    return bad


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: api_rules.py INCLUDE_DIR")
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    sys.exit(1 if problems else 0)
