"""The prehensile module: problems, hands, solve, solution files, pictures, errors."""
import json
import math
import os
import pathlib
import tempfile
import unittest

import numpy as np

import prehensile

DATA = pathlib.Path(os.environ["PREHENSILE_SOURCE_DIR"])
EXAMPLE1 = DATA / "resources" / "problems" / "example1.json"


class ModuleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.problem = prehensile.load_problem(EXAMPLE1)
        cls.result = prehensile.solve(cls.problem, starts=6, threads=2, seed=3)

    def test_load_problem_reads_the_file(self):
        self.assertEqual(self.problem.name, "example1")
        self.assertEqual(self.problem.dofs, 4)
        self.assertEqual(self.problem.contacts, 2)
        self.assertEqual(self.problem.starts, 64)

    def test_synergy_coordinates_come_with_each_solution(self):
        doc = json.loads(EXAMPLE1.read_text())
        doc["synergies"] = {"count": 2}
        problem = prehensile.problem_from_dict(doc, EXAMPLE1.parent)
        self.assertEqual(problem.dof_names, ["f1_j1", "f1_j2", "f2_j1", "f2_j2"])
        result = prehensile.solve(problem, starts=4, threads=2, seed=1, diagnose=False)
        self.assertGreater(len(result.solutions), 0)
        for s in result.solutions:
            self.assertEqual(np.asarray(s.z).shape, (2,))
        # Without synergies the coordinates are empty.
        self.assertEqual(np.asarray(self.result.solutions[0].z).size, 0)

    def test_bad_problem_names_file_and_field(self):
        with tempfile.TemporaryDirectory() as d:
            bad = pathlib.Path(d) / "bad.json"
            text = json.loads(EXAMPLE1.read_text())
            text["contacts"][0]["finger"] = "no_such_finger"
            bad.write_text(json.dumps(text))
            with self.assertRaises(RuntimeError) as caught:
                prehensile.load_problem(bad)
            self.assertIn("bad.json", str(caught.exception))
            self.assertIn("/contacts/0/finger", str(caught.exception))

    def test_problem_from_dict_matches_the_file(self):
        document = json.loads(EXAMPLE1.read_text())
        from_dict = prehensile.problem_from_dict(document, base_dir=EXAMPLE1.parent)
        self.assertEqual(json.loads(from_dict.to_json())["contacts"],
                         json.loads(self.problem.to_json())["contacts"])
        with self.assertRaises(RuntimeError):
            prehensile.problem_from_dict({"format": "prehensile-problem/1"})

    def test_hands_lists_the_shipped_plugins(self):
        ids = {h["id"]: h for h in prehensile.hands()}
        for hand in ("schunk_sah", "barrett_bh", "planar_two_finger"):
            self.assertIn(hand, ids)
            self.assertEqual(ids[hand]["source"], "plugin")
        self.assertEqual(ids["schunk_sah"]["fingers"], 3)

    def test_solve_gives_numpy_arrays_of_the_right_shapes(self):
        r = self.result
        self.assertEqual(r.stats["starts"], 6)
        self.assertEqual(r.stats["seed"], 3)
        self.assertGreater(len(r.solutions), 0)
        # Every distinct grasp is listed here, so the marked copies are all of them.
        self.assertEqual(len(r.solutions), r.stats["distinct"])
        self.assertEqual(r.stats["symmetric_copies"],
                         sum(x.symmetric_copy_of is not None for x in r.solutions))
        s = r.solutions[0]
        self.assertTrue(s.feasible)
        for q in (s.q_t, s.q_g, s.q_r, s.torques):
            self.assertIsInstance(q, np.ndarray)
            self.assertEqual(q.shape, (4,))
        self.assertEqual(s.palm_pose.shape, (4, 4))
        np.testing.assert_allclose(s.palm_pose[:3, :3] @ s.palm_pose[:3, :3].T, np.eye(3),
                                   atol=1e-9)
        self.assertEqual(s.contact_points.shape, (2, 3))
        self.assertEqual(s.forces.shape, (2, 3))
        self.assertEqual(s.contact_fingers, [0, 1])
        # Balance: the contact forces (planar, no external wrench) sum to zero.
        np.testing.assert_allclose(s.forces.sum(axis=0), np.zeros(3), atol=1e-4)
        energies = [x.energy for x in r.solutions]
        self.assertEqual(energies, sorted(energies))
        q = s.quality
        self.assertEqual(q["wrench_dim"], 3)
        self.assertGreaterEqual(q["epsilon"], 0.0)
        self.assertEqual(q["force_closure"], q["epsilon"] > 0)

    def test_progress_is_called_on_the_callers_thread(self):
        import threading
        seen = []
        main = threading.get_ident()

        def progress(p):
            seen.append((threading.get_ident(), p["starts_done"], p["starts_total"]))

        prehensile.solve(self.problem, starts=3, threads=1, seed=1, progress=progress)
        self.assertGreater(len(seen), 0)
        self.assertTrue(all(t == main for t, _, _ in seen))
        self.assertTrue(all(total == 3 for _, _, total in seen))
        self.assertLessEqual(max(done for _, done, _ in seen), 3)

    def test_a_failing_progress_callback_stops_the_solve(self):
        def progress(_):
            raise ValueError("stop here")

        with self.assertRaises(ValueError):
            prehensile.solve(self.problem, starts=20, threads=1, seed=1, progress=progress)

    def test_bad_arguments_are_refused(self):
        with self.assertRaises(ValueError):
            prehensile.solve(self.problem, starts=0)
        with self.assertRaises(ValueError):
            prehensile.solve(self.problem, threads=-1)
        with self.assertRaises(ValueError):
            prehensile.write_solution("x.json", self.result, rank_by="prettiness")

    def test_solution_file_round_trip_keeps_every_array(self):
        with tempfile.TemporaryDirectory() as d:
            path = pathlib.Path(d) / "solution.json"
            prehensile.write_solution(path, self.result)
            back = prehensile.read_solution(path)
            written = json.loads(path.read_text())
        self.assertEqual(len(back), len(self.result))
        # The stats dict is the file's stats object, field for field.
        self.assertEqual(self.result.stats, written["stats"])
        self.assertEqual(back.stats, written["stats"])
        for a, b in zip(self.result.solutions, back.solutions):
            for field in ("q_t", "q_g", "q_r", "torques", "palm_pose", "contact_points",
                          "contact_normals", "forces", "moments"):
                np.testing.assert_allclose(getattr(b, field), getattr(a, field), rtol=0,
                                           atol=1e-12, err_msg=field)
            for field in ("energy", "clearance", "clearance_grasping",
                          "clearance_finger_finger", "clearance_finger_palm"):
                x, y = getattr(a, field), getattr(b, field)
                self.assertTrue(x == y or (math.isnan(x) and math.isnan(y)) or
                                abs(x - y) <= 1e-12 * max(1.0, abs(x)), field)
            self.assertEqual(a.feasible, b.feasible)
            self.assertEqual(a.stop_reason, b.stop_reason)
            self.assertEqual(a.symmetric_copy_of, b.symmetric_copy_of)
            self.assertAlmostEqual(a.quality["epsilon"], b.quality["epsilon"], places=9)

    def test_read_solution_names_a_missing_file(self):
        with self.assertRaises(RuntimeError) as caught:
            prehensile.read_solution("/nonexistent/solution.json")
        self.assertIn("/nonexistent/solution.json", str(caught.exception))

    @unittest.skipUnless(hasattr(prehensile, "render"), "built without the renderer")
    def test_render_returns_an_rgba_picture_of_the_grasp(self):
        s = self.result.solutions[0]
        image = prehensile.render(s, size=(96, 64), view="front")
        self.assertEqual(image.shape, (64, 96, 4))
        self.assertEqual(image.dtype, np.uint8)
        # Something is drawn: not a single colour.
        self.assertGreater(len(np.unique(image.reshape(-1, 4), axis=0)), 10)
        with self.assertRaises(ValueError):
            prehensile.render(s, view="sideways")


if __name__ == "__main__":
    unittest.main()
