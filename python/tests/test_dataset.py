"""scripts/grasp_dataset.py: shards, one solution file per object, an index, resuming."""
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import unittest

SOURCE = pathlib.Path(os.environ["PREHENSILE_SOURCE_DIR"])
SCRIPT = SOURCE / "scripts" / "grasp_dataset.py"


def run(*args):
    return subprocess.run([sys.executable, str(SCRIPT), *args], capture_output=True, text=True)


class DatasetTest(unittest.TestCase):
    def test_shards_cover_the_folder_once_and_a_rerun_resumes(self):
        with tempfile.TemporaryDirectory() as d:
            d = pathlib.Path(d)
            objects = d / "objects"
            objects.mkdir()
            for name in ("mug", "box"):
                for f in (SOURCE / "objects" / name).iterdir():
                    shutil.copy(f, objects / f.name)
            (objects / "notes.txt").write_text("not a mesh\n")
            out = d / "out"
            common = ["--template", str(SOURCE / "objects" / "mug" / "mug.json"), "--objects",
                      str(objects), "--out", str(out), "--grasps", "1", "--starts", "2",
                      "--threads", "2", "--quiet"]
            for shard in ("1/2", "2/2"):
                r = run(*common, "--shard", shard)
                self.assertEqual(r.returncode, 0, r.stderr)
            solutions = sorted(p.name for p in out.glob("*.solution.json"))
            self.assertEqual(solutions, ["box.solution.json", "mug.solution.json"])
            for name in solutions:
                doc = json.loads((out / name).read_text())
                self.assertEqual(doc["format"], "prehensile-solution/1")
                self.assertLessEqual(len(doc["solutions"]), 1)
                self.assertEqual(doc["stats"]["starts"], 2)
            index = json.loads((out / "index.json").read_text())
            self.assertEqual([e["object"] for e in index["objects"]], ["box.obj", "mug.stl"])
            self.assertTrue(all(e["status"] == "solved" for e in index["objects"]))

            # A rerun finds everything done and leaves the files alone.
            before = {p: p.stat().st_mtime_ns for p in out.glob("*.solution.json")}
            r = run(*common)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(before, {p: p.stat().st_mtime_ns for p in out.glob("*.solution.json")})

    def test_bad_shard_is_refused(self):
        r = run("--template", "t.json", "--objects", ".", "--out", "o", "--shard", "3/2")
        self.assertEqual(r.returncode, 2)
        self.assertIn("1 <= I <= N", r.stderr)


if __name__ == "__main__":
    unittest.main()
