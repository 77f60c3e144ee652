"""Ctrl-C during prehensile.solve cancels the search and raises KeyboardInterrupt promptly."""
import signal
import subprocess
import sys
import time
import unittest

CHILD = r"""
import os, sys, prehensile
p = prehensile.load_problem(os.path.join(os.environ["PREHENSILE_SOURCE_DIR"],
                                         "resources/problems/example2.json"))
print("solving", flush=True)
try:
    prehensile.solve(p, starts=100000, threads=1)
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(3)
sys.exit(0)
"""


class InterruptTest(unittest.TestCase):
    def test_sigint_cancels_the_solve(self):
        child = subprocess.Popen([sys.executable, "-c", CHILD], stdout=subprocess.PIPE, text=True)
        self.assertEqual(child.stdout.readline().strip(), "solving")
        time.sleep(1.0)
        sent = time.monotonic()
        child.send_signal(signal.SIGINT)
        try:
            out, _ = child.communicate(timeout=60)
        except subprocess.TimeoutExpired:
            child.kill()
            self.fail("solve did not stop within 60 s of SIGINT")
        self.assertEqual(child.returncode, 3, out)
        self.assertIn("interrupted", out)
        # The search stops within a start's step (example 2's starts take tens of ms), not
        # after the 100000 starts asked for (about an hour).
        self.assertLess(time.monotonic() - sent, 10)


if __name__ == "__main__":
    unittest.main()
