"""A one-test JUnit result for the workspace checks that `make test` runs (catkin_run_tests_target)."""
import os
from xml.sax.saxutils import escape


def write_result(path, suite, classname, name, problems):
    """Writes a testsuite of one testcase that fails with `problems` (a list of lines) if any."""
    failure = ("<failure message=\"%s\">%s</failure>" % (
        escape(problems[0], {'"': "&quot;"}), escape("\n".join(problems))) if problems else "")
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as out:
        out.write('<?xml version="1.0" encoding="UTF-8"?>\n'
                  f'<testsuite name="{suite}" tests="1" failures="{int(bool(problems))}"'
                  ' errors="0" skipped="0">\n'
                  f'  <testcase classname="{classname}" name="{name}">{failure}</testcase>\n'
                  '</testsuite>\n')


def report_check(suite, name, problems, result_path=None):
    """Prints each problem and the verdict, writes the JUnit result when a path is given, and
    returns the exit status (1 when there are problems)."""
    for line in problems:
        print(line)
    if result_path:
        write_result(result_path, suite, suite, name, problems)
    print(f"{suite}: " + ("FAILED" if problems else "ok"))
    return 1 if problems else 0
