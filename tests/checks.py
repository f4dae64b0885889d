"""The Python twin of tests/check.h for the tests that drive the program: check() counts and
reports each assertion, finish() prints the summary line "N passed, M failed" and exits with
the test's status. run() runs a command with a time limit, as a bad input must never hang.

    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    from checks import check, finish, run
"""
import subprocess
import sys

_counts = {"passed": 0, "failed": 0}


def check(cond, what):
    """One assertion: counted, and `what` printed on stderr when it fails."""
    if cond:
        _counts["passed"] += 1
    else:
        _counts["failed"] += 1
        print("FAIL:", what, file=sys.stderr)
    return bool(cond)


def failures():
    return _counts["failed"]


def finish():
    print(f"{_counts['passed']} passed, {_counts['failed']} failed")
    sys.exit(1 if _counts["failed"] else 0)


def run(*args, timeout=5):
    """(exit code, stdout, stderr) of the command; exit code None when it ran past timeout."""
    try:
        p = subprocess.run(list(args), capture_output=True, text=True, timeout=timeout,
                           errors="replace")
        return p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired:
        return None, "", "timeout"
