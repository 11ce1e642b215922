#!/usr/bin/env python3
"""Issue 15 item 7, "no parameter reaches a shell": no library, node or tool source of the
workspace (src/*/src, src/*/include, src/*/lissa; tests excluded: they run fixed command lines)
calls a shell or a shell-parsing spawner. A child process is started only by
ftncfm_core::runProcess (posix_spawn with an argument vector, no shell), so a parameter value
such as "x; rm -rf ~" stays one argument. The check also fails on a planted call, so it can fail.
Usage: check_no_shell.py SRC_DIR [JUNIT_XML]"""
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from junit import report_check  # noqa: E402

# Calls that hand a string to /bin/sh (or search PATH with one), and the shell named directly.
SHELL_CALL = re.compile(r"\b(?:std::)?(?:system|popen|execlp|execvp|execvpe|wordexp)\s*\(|\"/bin/(?:ba)?sh\"")
SOURCE_DIRS = ("src", "include", "lissa")


def offending_lines(src_dir):
    found = []
    for package in sorted(os.listdir(src_dir)):
        for part in SOURCE_DIRS:
            top = os.path.join(src_dir, package, part)
            for folder, dirs, files in os.walk(top):
                dirs[:] = [d for d in dirs if d != "test"]
                for name in sorted(files):
                    if not name.endswith((".cpp", ".h", ".hpp", ".cc")):
                        continue
                    path = os.path.join(folder, name)
                    with open(path, errors="replace") as f:
                        for number, line in enumerate(f, 1):
                            code = line.split("//", 1)[0]
                            if SHELL_CALL.search(code):
                                found.append(f"{path}:{number}: {line.strip()}")
    return found


def problems(src_dir):
    found = [f"a shell call in workspace code: {line}" for line in offending_lines(src_dir)]
    with tempfile.TemporaryDirectory() as planted:
        os.makedirs(os.path.join(planted, "pkg", "src"))
        with open(os.path.join(planted, "pkg", "src", "bad.cpp"), "w") as f:
            f.write('void f(const char* p) { std::system(p); }\n')
        if not offending_lines(planted):
            found.append("control: a planted std::system call was not found")
    return found


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    sys.exit(report_check("network", "no_shell", problems(sys.argv[1]),
                          sys.argv[2] if len(sys.argv) > 2 else None))
