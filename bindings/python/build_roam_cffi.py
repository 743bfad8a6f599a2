#!/usr/bin/python3
"""Builds the cffi extension module `_roam_cffi` from plugin_api/roam.h (API / out-of-line mode).

The cdef is derived from the real header mechanically, so the binding cannot drift from it:
  - comments are removed and continuation lines joined;
  - preprocessor conditionals are evaluated for a C (not C++), non-Windows compiler;
  - object-like macros become constants: integer literals keep their value (cffi checks it
    against the compiler), integer expressions become `#define NAME ...` (the compiler fills
    them in), float literals become `static const float NAME;`; empty, attribute and
    brace-initialiser macros (the include guard, ROAM_API, ROAM_ZERO_INIT) are dropped, and so
    are function-like macros;
  - the ROAM_API marker is dropped;
  - `static inline T f(void) { ... }` becomes the declaration `T f(void);`, so the
    roam_*_default() helpers are compiled by the C compiler and callable from Python.
Anything the rules do not recognise stops the build, so a header change is seen here first.

  /usr/bin/python3 build_roam_cffi.py --header plugin_api/roam.h --lib-dir build/runtime --out-dir OUT
  /usr/bin/python3 build_roam_cffi.py --header plugin_api/roam.h --print-cdef
"""
import argparse
import os
import re
import sys

MODULE_NAME = "_roam_cffi"

# Callbacks into Python (cffi `extern "Python"`): one C trampoline per callback type of roam.h;
# user_data carries a cffi handle that says which Python object the call is for.
EXTERN_PYTHON = """
extern "Python" void _roam_py_log(roam_log_level, roam_log_item, const char*, void*);
extern "Python" void _roam_py_goal_done(roam_goal_ticket, const roam_goal_result*, void*);
extern "Python" void _roam_py_pose(roam_character, const roam_pose*, void*);
extern "Python" void _roam_py_event(roam_character, roam_character_event_type, uint64_t, void*);
"""

_FLOAT_LITERAL = re.compile(r"^[-+]?(\d+\.\d*|\.\d+|\d+)([eE][-+]?\d+)?[fF]$|^[-+]?(\d+\.\d*|\.\d+)([eE][-+]?\d+)?$")
_INT_LITERAL = re.compile(r"^[-+]?(0[xX][0-9a-fA-F]+|\d+)[uUlL]*$")


class HeaderError(Exception):
    pass


def strip_comments(text):
    """Removes /* */ and // comments, leaving string literals alone (keeps line count)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            out.append(text[i:j + 1])
            i = j + 1
        elif text.startswith("/*", i):
            j = text.find("*/", i + 2)
            if j < 0:
                raise HeaderError("unterminated comment")
            out.append("\n" * text.count("\n", i, j) or " ")
            i = j + 2
        elif text.startswith("//", i):
            j = text.find("\n", i)
            i = n if j < 0 else j
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _eval_condition(directive, arg, defined):
    arg = arg.strip()
    if directive == "ifdef":
        return arg in defined
    if directive == "ifndef":
        return arg not in defined
    # `#if` / `#elif`: only defined(X), !defined(X) and && / || of them are understood.
    expr = re.sub(r"!\s*defined\s*\(\s*(\w+)\s*\)", lambda m: " False " if m.group(1) in defined else " True ", arg)
    expr = re.sub(r"defined\s*\(\s*(\w+)\s*\)", lambda m: " True " if m.group(1) in defined else " False ", expr)
    expr = expr.replace("&&", " and ").replace("||", " or ")
    if not re.fullmatch(r"[\sA-Za-z()]*", expr) or set(re.findall(r"\w+", expr)) - {"True", "False", "and", "or", "not"}:
        raise HeaderError("cannot evaluate #%s %s" % (directive, arg))
    return bool(eval(expr))  # only True/False/and/or left: safe


def preprocess(text):
    """Returns (C lines without preprocessor lines, [(name, value)] object-like macros in order)."""
    text = strip_comments(text).replace("\\\n", " ")
    defined = set()  # a C compiler on Linux: no __cplusplus, no _WIN32
    macros = []
    stack = []  # per open conditional: [this branch active, some branch taken, parent active]
    active = True
    lines = []
    for raw in text.split("\n"):
        line = raw.strip()
        m = re.match(r"#\s*(\w+)\s*(.*)$", line)
        if not m:
            if active:
                lines.append(raw)
            continue
        directive, arg = m.group(1), m.group(2).strip()
        if directive in ("if", "ifdef", "ifndef"):
            value = active and _eval_condition(directive, arg, defined)
            stack.append([value, value, active])
        elif directive == "elif":
            if not stack:
                raise HeaderError("#elif without #if")
            top = stack[-1]
            top[0] = top[2] and not top[1] and _eval_condition("if", arg, defined)
            top[1] = top[1] or top[0]
        elif directive == "else":
            if not stack:
                raise HeaderError("#else without #if")
            top = stack[-1]
            top[0] = top[2] and not top[1]
            top[1] = True
        elif directive == "endif":
            if not stack:
                raise HeaderError("#endif without #if")
            stack.pop()
        elif not active:
            pass
        elif directive == "define":
            dm = re.match(r"(\w+)(\(?)(.*)$", arg)
            if not dm:
                raise HeaderError("bad #define " + arg)
            name, paren, value = dm.group(1), dm.group(2), dm.group(3).strip()
            defined.add(name)
            if not paren:  # object-like; function-like macros are dropped
                macros.append((name, value))
        elif directive == "undef":
            defined.discard(arg)
        elif directive == "include":
            pass  # <stddef.h>, <stdint.h>: cffi knows their types
        else:
            raise HeaderError("unexpected #%s" % directive)
        active = all(s[0] for s in stack)
    if stack:
        raise HeaderError("unterminated #if")
    return lines, macros


def constant_declarations(macros):
    """cdef lines for the object-like macros that are constants; a list of dropped names."""
    decls, dropped = [], []
    for name, value in macros:
        if not value or "__attribute__" in value or "__declspec" in value or value.startswith("{"):
            dropped.append(name)
        elif _FLOAT_LITERAL.match(value):
            decls.append("static const float %s;" % name)
        elif _INT_LITERAL.match(value):
            decls.append("#define %s %s" % (name, re.sub(r"[uUlL]+$", "", value)))
        elif re.fullmatch(r"[\w\s()<>|&+\-*/~^,]+", value):
            decls.append("#define %s ..." % name)  # an integer expression (ROAM_ABI_VERSION)
        else:
            raise HeaderError("macro %s = %r: neither a constant nor a known marker" % (name, value))
    return decls, dropped


def declare_inline_functions(code):
    """`static inline T f(void) { body }` -> `T f(void);` (brace-matched bodies)."""
    out, pos = [], 0
    pattern = re.compile(r"static\s+inline\s+([^;{}()]+?\(\s*[^;{}()]*\))\s*\{")
    while True:
        m = pattern.search(code, pos)
        if not m:
            out.append(code[pos:])
            return "".join(out)
        out.append(code[pos:m.start()])
        out.append(" ".join(m.group(1).split()) + ";")
        depth, i = 1, m.end()
        while depth:
            if i >= len(code):
                raise HeaderError("unterminated inline function " + m.group(1))
            depth += {"{": 1, "}": -1}.get(code[i], 0)
            i += 1
        pos = i


def header_cdef(header_text):
    """The cffi cdef (without the extern "Python" part) for the text of roam.h."""
    lines, macros = preprocess(header_text)
    decls, dropped = constant_declarations(macros)
    code = "\n".join(lines)
    for name in dropped:
        if name != "ROAM_API" and re.search(r"\b%s\b" % name, declare_inline_functions(code)):
            raise HeaderError("%s is used outside an inline body but was dropped" % name)
    code = re.sub(r"\bROAM_API\b", "", code)
    code = declare_inline_functions(code)
    code = re.sub(r"\n\s*\n+", "\n", code).strip()
    return "\n".join(decls) + "\n" + code + "\n"


def api_function_names(header_text):
    """Every function marked ROAM_API (what the library exports)."""
    return re.findall(r"\bROAM_API\b[^;(]*?\b(roam_\w+)\s*\(", strip_comments(header_text))


def inline_function_names(header_text):
    return re.findall(r"static\s+inline\s+[^;{}()]*?\b(roam_\w+)\s*\(", strip_comments(header_text))


def make_ffi(header, lib_dir):
    import cffi
    with open(header, encoding="utf-8") as f:
        text = f.read()
    ffi = cffi.FFI()
    ffi.cdef(header_cdef(text) + EXTERN_PYTHON)
    lib_dir = os.path.abspath(lib_dir)
    ffi.set_source(
        MODULE_NAME,
        '#include "roam.h"\n',
        include_dirs=[os.path.dirname(os.path.abspath(header))],
        library_dirs=[lib_dir],
        libraries=["roam"],
        extra_link_args=["-Wl,-rpath," + lib_dir])
    return ffi


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--header", required=True, help="plugin_api/roam.h")
    parser.add_argument("--lib-dir", help="the directory holding libroam.so")
    parser.add_argument("--out-dir", help="where _roam_cffi*.so (and its .c/.o) go")
    parser.add_argument("--print-cdef", action="store_true", help="print the derived cdef and stop")
    parser.add_argument("--quiet", action="store_true")
    args = parser.parse_args(argv)
    if args.print_cdef:
        with open(args.header, encoding="utf-8") as f:
            sys.stdout.write(header_cdef(f.read()) + EXTERN_PYTHON)
        return 0
    if not args.lib_dir or not args.out_dir:
        parser.error("--lib-dir and --out-dir are needed to build")
    os.makedirs(args.out_dir, exist_ok=True)
    ffi = make_ffi(args.header, args.lib_dir)
    path = ffi.compile(tmpdir=args.out_dir, verbose=not args.quiet)
    print("built " + path)
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except HeaderError as e:
        sys.exit("build_roam_cffi.py: roam.h: %s" % e)
