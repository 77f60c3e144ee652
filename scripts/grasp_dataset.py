#!/usr/bin/env python3
"""Builds a grasp data set: one hand over a folder of meshes, N grasps per object.

Every mesh (*.stl, *.obj, *.ply, *.off, *.dae, *.glb, *.gltf) of OBJECTS, in file-name order,
is solved with the template problem's hand, contacts and settings; the best N grasps go to
OUT/<stem>.solution.json and OUT/index.json lists every object's file, status and grasp
count. An object's contact regions come from <stem>.json beside its mesh (an object document,
or a problem whose "object" member is used), else from the template's object (its "regions",
"unit" or "scale"). See docs/batch.md.

Resumable: solution files are written atomically, and objects whose file exists are skipped.
--shard I/N (1 <= I <= N) takes the objects k with k mod N == I - 1, so N jobs together cover
the folder once; run --index-only afterwards to list every shard's files in one index.
"""
import argparse
import json
import os
import pathlib
import signal
import sys
import tempfile
import time

MESH_SUFFIXES = {".stl", ".obj", ".ply", ".off", ".dae", ".glb", ".gltf"}


def parse_shard(text):
    try:
        i, n = (int(x) for x in text.split("/"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"--shard expects I/N, got '{text}'") from None
    if not 1 <= i <= n:
        raise argparse.ArgumentTypeError(f"--shard expects 1 <= I <= N, got '{text}'")
    return i, n


def arguments(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--template", required=True, type=pathlib.Path,
                   help="problem file giving the hand, contacts, springs and solver settings")
    p.add_argument("--objects", required=True, type=pathlib.Path, help="folder of mesh files")
    p.add_argument("--out", required=True, type=pathlib.Path, help="output folder")
    p.add_argument("--hand", help="hand id or sidecar replacing the template's")
    p.add_argument("--grasps", type=int, default=8, help="grasps kept per object (default 8)")
    p.add_argument("--starts", type=int, help="starts per object (default: 4 x --grasps)")
    p.add_argument("--threads", type=int, default=0, help="solver threads (0: all cores)")
    p.add_argument("--seed", type=int, default=1,
                   help="base seed; object k is solved with seed + k (default 1)")
    p.add_argument("--shard", type=parse_shard, default=(1, 1), metavar="I/N")
    p.add_argument("--force", action="store_true", help="solve objects already done again")
    p.add_argument("--index-only", action="store_true",
                   help="only rewrite OUT/index.json from the solution files present")
    p.add_argument("--quiet", action="store_true")
    a = p.parse_args(argv)
    if a.grasps < 1:
        p.error("--grasps must be at least 1")
    if a.starts is not None and a.starts < 1:
        p.error("--starts must be at least 1")
    return a


def meshes(folder):
    if not folder.is_dir():
        sys.exit(f"grasp_dataset: --objects {folder}: not a folder")
    return sorted(f for f in folder.iterdir() if f.suffix.lower() in MESH_SUFFIXES and f.is_file())


def object_spec(mesh, template_object):
    """The problem's "object" for a mesh: its own <stem>.json, else the template's fields."""
    own = mesh.with_suffix(".json")
    if own.is_file():
        try:
            doc = json.loads(own.read_text())
        except json.JSONDecodeError as e:
            raise ValueError(f"{own}: not JSON: {e}") from None
        spec = dict(doc.get("object", doc))
    else:
        if template_object.get("type") != "mesh":
            raise ValueError(f"{mesh}: no {own.name} beside it and the template's object is "
                             f"not a mesh, so there are no contact regions to use")
        spec = dict(template_object)
    spec["type"] = "mesh"
    spec["file"] = str(mesh.resolve())
    return spec


def write_json_atomically(path, value):
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.")
    with os.fdopen(fd, "w") as f:
        json.dump(value, f, indent=2)
        f.write("\n")
    os.replace(tmp, path)


def write_index(out, objects):
    entries = []
    for mesh in objects:
        solution = out / f"{mesh.stem}.solution.json"
        entry = {"object": mesh.name, "mesh": str(mesh.resolve()), "solution": solution.name}
        if solution.is_file():
            doc = json.loads(solution.read_text())
            entry["status"] = "solved"
            entry["grasps"] = len(doc.get("solutions", []))
            entry["best_energy"] = (doc["solutions"][0]["energy"] if doc.get("solutions")
                                    else None)
        elif (out / f"{mesh.stem}.error.txt").is_file():
            entry["status"] = "failed"
            entry["error"] = (out / f"{mesh.stem}.error.txt").read_text().strip()
        else:
            entry["status"] = "pending"
        entries.append(entry)
    write_json_atomically(out / "index.json", {"format": "prehensile-dataset-index/1",
                                               "objects": entries})
    return entries


def main(argv):
    a = arguments(argv)
    import prehensile  # after argument errors, which need no module

    objects = meshes(a.objects)
    a.out.mkdir(parents=True, exist_ok=True)
    if a.index_only:
        entries = write_index(a.out, objects)
        print(f"grasp_dataset: index of {len(entries)} objects in {a.out / 'index.json'}")
        return 0
    try:
        template = json.loads(a.template.read_text())
    except (OSError, json.JSONDecodeError) as e:
        sys.exit(f"grasp_dataset: --template {a.template}: {e}")
    if a.hand:
        template["hand"] = a.hand
    # The template's relative hand path is relative to the template's folder.
    base_dir = a.template.resolve().parent
    index, count = a.shard
    starts = a.starts or 4 * a.grasps
    failures = 0
    mine = [(k, m) for k, m in enumerate(objects) if k % count == index - 1]
    for done, (k, mesh) in enumerate(mine, 1):
        out = a.out / f"{mesh.stem}.solution.json"
        error_file = a.out / f"{mesh.stem}.error.txt"
        if out.is_file() and not a.force:
            continue
        began = time.monotonic()
        try:
            document = dict(template, name=mesh.stem, object=object_spec(mesh, template.get("object", {})))
            problem = prehensile.problem_from_dict(document, base_dir=base_dir)
            result = prehensile.solve(problem, starts=starts, threads=a.threads, seed=a.seed + k)
            prehensile.write_solution(out, result, max_solutions=a.grasps)
            error_file.unlink(missing_ok=True)
            status = f"{min(len(result.solutions), a.grasps)} grasps"
        except (RuntimeError, ValueError) as e:
            failures += 1
            error_file.write_text(f"{e}\n")
            status = f"failed: {e}"
        if not a.quiet:
            print(f"[{done}/{len(mine)}] {mesh.name}: {status} ({time.monotonic() - began:.1f} s)",
                  file=sys.stderr, flush=True)
    write_index(a.out, objects)
    return 3 if failures else 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except KeyboardInterrupt:
        # The object being solved is not written; a rerun takes it up again.
        sys.exit(128 + signal.SIGINT)
