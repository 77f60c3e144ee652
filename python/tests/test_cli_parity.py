"""The module's example-2 solution is the CLI's for the same seed, field by field."""
import json
import os
import pathlib
import subprocess
import tempfile
import unittest

import numpy as np

import prehensile

DATA = pathlib.Path(os.environ["PREHENSILE_SOURCE_DIR"])
CLI = os.environ["PREHENSILE_CLI"]
STARTS, SEED, THREADS = 6, 5, 2

# Fields that measure the machine, not the grasp.
TIMING = {"solve_time_ms", "wall_time_ms", "compute_time_ms", "quality_ms"}


def without_timing(value):
    if isinstance(value, dict):
        return {k: without_timing(v) for k, v in value.items() if k not in TIMING}
    if isinstance(value, list):
        return [without_timing(v) for v in value]
    return value


class CliParityTest(unittest.TestCase):
    def test_example2_matches_the_cli(self):
        with tempfile.TemporaryDirectory() as d:
            cli_out = pathlib.Path(d) / "cli.json"
            py_out = pathlib.Path(d) / "module.json"
            subprocess.run([CLI, "solve", "--example", "2", "--starts", str(STARTS), "--seed",
                            str(SEED), "--threads", str(THREADS), "--quiet", "--out",
                            str(cli_out)], check=True, stdout=subprocess.DEVNULL)
            problem = prehensile.load_problem(DATA / "resources" / "problems" / "example2.json")
            result = prehensile.solve(problem, starts=STARTS, seed=SEED, threads=THREADS)
            prehensile.write_solution(py_out, result)
            cli_doc = json.loads(cli_out.read_text())
            py_doc = json.loads(py_out.read_text())
            cli_result = prehensile.read_solution(cli_out)

        self.assertEqual(py_doc["stats"]["starts"], STARTS)
        self.assertEqual(py_doc["stats"]["seed"], SEED)
        self.assertGreater(len(py_doc["solutions"]) + ("best_infeasible" in py_doc), 0)
        # Every field of the two files, solutions, stats and problem alike.
        self.assertEqual(without_timing(py_doc), without_timing(cli_doc))
        # And the module's arrays are the CLI file's numbers.
        self.assertEqual(len(result.solutions), len(cli_result.solutions))
        for a, b in zip(result.solutions, cli_result.solutions):
            for field in ("q_t", "q_g", "q_r", "torques", "palm_pose", "contact_points",
                          "forces"):
                np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0,
                                           atol=1e-12, err_msg=field)
            self.assertEqual(a.energy, b.energy)


if __name__ == "__main__":
    unittest.main()
