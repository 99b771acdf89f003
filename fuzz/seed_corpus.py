"""Makes the fuzz targets' seed corpora: CORPUS/<target>/seeds/ from fuzz/seeds/ (the JSON files
and tiny probes), the probes of $IBL_DATA_DIR (default ../shared/data beside the checkout), and the
models of the data folder and Debian's assimp test models; each seed is the file with the
leading bytes that make the target read it as what it is (fuzz/fuzz_*.cpp). Small files only
(probes up to 128 KiB, models up to 64 KiB; fuzz/seeds/probes has tiny probes of every format and
layout): a seed of a megabyte takes a second an input under the sanitizers.
CORPUS/<target>/found/ is made empty for what fuzzing adds.

    python3 fuzz/seed_corpus.py CORPUS
"""

import os
import pathlib
import shutil
import sys

HERE = pathlib.Path(__file__).resolve().parent
DATA = pathlib.Path(os.environ.get("IBL_DATA_DIR", HERE.parent.parent / "shared" / "data"))
PROBE_BYTES, MODEL_BYTES = 128 << 10, 64 << 10

# The byte that picks each format, in the order of the targets' tables.
PROBE_FORMATS = [".hdr", ".pfm", ".exr", ".png", ".tif", ".jpg"]
DETECT_LAYOUT = 6  # one past the six layouts: the probe's own layout is detected
SCENE_FORMATS = [".obj", ".3ds", ".gltf", ".glb", ".ply", ".stl", ".wrl"]
JOB_FILES = ["light_set.json", "render_job.json", "composite_job.json"]


def small_files(folders, extensions, max_bytes):
    for folder in folders:
        if folder.is_dir():
            for path in sorted(folder.rglob("*")):
                if path.suffix.lower() in extensions and path.is_file() and path.stat().st_size <= max_bytes:
                    yield path


def write(folder: pathlib.Path, name: str, prefix: bytes, path: pathlib.Path) -> None:
    (folder / name).write_bytes(prefix + path.read_bytes())


def main() -> int:
    corpus = pathlib.Path(sys.argv[1])
    counts = {}
    for target in ("fuzz_probe", "fuzz_scene", "fuzz_job_files"):
        for part in ("seeds", "found"):
            shutil.rmtree(corpus / target / part, ignore_errors=True)
            (corpus / target / part).mkdir(parents=True)
    probes = corpus / "fuzz_probe" / "seeds"
    for i, path in enumerate(small_files([HERE / "seeds" / "probes", DATA / "probes"], PROBE_FORMATS, PROBE_BYTES)):
        write(probes, f"{i:03}{path.suffix}", bytes([PROBE_FORMATS.index(path.suffix.lower()), DETECT_LAYOUT]), path)
    scenes = corpus / "fuzz_scene" / "seeds"
    for i, path in enumerate(small_files([DATA / "models", pathlib.Path("/usr/share/assimp/models")], SCENE_FORMATS,
                                         MODEL_BYTES)):
        write(scenes, f"{i:03}{path.suffix}", bytes([SCENE_FORMATS.index(path.suffix.lower())]), path)
    jobs = corpus / "fuzz_job_files" / "seeds"
    for i, name in enumerate(JOB_FILES):
        write(jobs, name, bytes([i]), HERE / "seeds" / name)
    for target in ("fuzz_probe", "fuzz_scene", "fuzz_job_files"):
        counts[target] = len(list((corpus / target / "seeds").iterdir()))
        if counts[target] == 0:
            print(f"no seeds for {target}: is {DATA} there?", file=sys.stderr)
            return 1
    print(", ".join(f"{target}: {n} seeds" for target, n in counts.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
