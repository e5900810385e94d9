"""What the CTest cases of the Python tools share (imported by file name: each
case runs as a script from this directory)."""
import subprocess
import sys


def run(cmd, want_rc=0):
    """Runs cmd; exits the test with its output unless it returned want_rc."""
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != want_rc:
        sys.exit("%s: exit %d, expected %d\n%s%s" % (" ".join(cmd), p.returncode, want_rc,
                                                      p.stdout, p.stderr))
    return p
