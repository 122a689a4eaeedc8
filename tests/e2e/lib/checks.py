"""The e2e tests' checks in Python (their heredocs; common.sh puts this folder on
PYTHONPATH): check(NAME, OK) prints "ok   NAME" or "FAIL NAME", as common.sh's check does,
and counts the failures; done() ends the script, with status 1 if any check failed."""
import sys

failed = 0


def check(name, ok):
    global failed
    print(("ok   " if ok else "FAIL ") + name)
    failed += 0 if ok else 1
    return ok


def done():
    sys.exit(1 if failed else 0)
