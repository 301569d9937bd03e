#!/usr/bin/env python3
"""`flurry farm slurm` on a real single-node Slurm (tests/farm/slurm_cluster.py), end to end:

1. tests/farm/small_clip.toml (48 frames, 160 x 90) baked and rendered in 4 chunks through
   Slurm with the one printed sbatch command: every frame byte-identical to a single-machine
   `flurry render --frames`, the clip complete (ffprobe counts its frames), status all done;
2. one chunk made to fail honestly: a folder stands where one of its frames must be written,
   so the render cannot rename the frame into place. Resubmitting with the line `flurry farm
   status` prints reruns that chunk, which fails; the encode after it is cancelled by Slurm
   (kill_invalid_depend), no clip is made, and status names the chunk as failed;
3. the folder removed, the same printed line completes the chunk and the clip.

    clip_test.py FLURRY_BINARY SOURCE_DIR
"""
import filecmp
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from slurm_cluster import cluster_or_skip  # noqa: E402

flurry, source = sys.argv[1], sys.argv[2]
scene = os.path.join(source, "tests", "farm", "small_clip.toml")
SIZE = ["--width", "160", "--height", "90"]
CHUNKS, BROKEN = 4, 2  # the chunk made to fail
# Seconds one pass through Slurm may take: the bake, 4 chunks 2 at a time, the encode; measured
# about 10 s here.
PASS_S = 60


def fail(message, out=None):
    print("FAILED: " + message)
    logs = os.path.join(out, "logs") if out else ""
    for name in sorted(os.listdir(logs)) if os.path.isdir(logs) else []:
        with open(os.path.join(logs, name), errors="replace") as f:
            print(f"--- {name}:\n{f.read()[-2000:]}")
    sys.exit(1)


def flurry_run(*args):
    return subprocess.run([flurry, *args], capture_output=True, text=True)


def status(out):
    """flurry farm status: (exit code, its lines, the resubmission line or None)."""
    r = flurry_run("farm", "status", out)
    lines = r.stdout.strip().splitlines()
    resubmit = lines[-1] if r.returncode == 1 and "sbatch" in lines[-1] else None
    return r.returncode, lines, resubmit


def resubmits_broken(line):
    """The line resubmits the broken chunk alone (with the plan's throttle), then the encode."""
    return bool(line) and re.search(rf"--array={BROKEN}(%\d+)? .*encode\.sbatch", line)


def clip_frames(path):
    r = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                        "-show_entries", "stream=nb_read_frames", "-of", "csv=p=0", path],
                       capture_output=True, text=True)
    return int(r.stdout.strip()) if r.returncode == 0 else -1


def check_complete(out, reference, frames):
    names = sorted(f for f in os.listdir(reference) if f.endswith(".png"))
    if len(names) != frames:
        fail(f"the single-machine render wrote {len(names)} frames, the plan has {frames}")
    got = sorted(f for f in os.listdir(os.path.join(out, "frames")) if f.endswith(".png"))
    if got != names:
        fail(f"the farm wrote {len(got)} frames, not the {len(names)} of one machine", out)
    _, mismatch, errors = filecmp.cmpfiles(reference, os.path.join(out, "frames"), names,
                                           shallow=False)
    if mismatch or errors:
        fail(f"frames differ from one machine's: {mismatch + errors}", out)
    if clip_frames(os.path.join(out, "clip.mp4")) != frames:
        fail(f"clip.mp4 has {clip_frames(os.path.join(out, 'clip.mp4'))} frames, not {frames}",
             out)
    code, lines, _ = status(out)
    if code != 0:
        fail("farm status is not all done:\n" + "\n".join(lines), out)


def submit(cluster, command, out):
    """Runs a printed command line and waits until the queue is empty; the last job's id."""
    start = time.monotonic()
    r = cluster.shell(command)
    cluster.wait_idle(PASS_S)
    print(f"  {command}\n  ... through Slurm in {time.monotonic() - start:.1f} s")
    ids = re.findall(r"\d+", r.stdout.strip().splitlines()[-1]) if r.stdout.strip() else []
    if not ids:
        fail(f"no job id in the output of {command}: {r.stdout}", out)
    return ids[-1]


def sabotage(out, plan):
    """A folder, not empty, where a frame of the broken chunk goes: the render's rename of the
    frame onto it fails, as any unwritable output would."""
    chunk = plan["chunks"][BROKEN]
    frame = os.path.join(out, "frames", "frame_%05d.png" % (chunk["first"] + 1))
    os.remove(frame)
    os.makedirs(os.path.join(frame, "in_the_way"))
    os.remove(os.path.join(out, "clip.mp4"))
    return frame


def main():
    with cluster_or_skip() as cluster, tempfile.TemporaryDirectory() as work:
        out, reference = os.path.join(work, "out"), os.path.join(work, "reference")
        r = flurry_run("farm", "slurm", scene, "--chunks", str(CHUNKS), "-o", out,
                       "--every", "0.5", "--throttle", "2", *SIZE)
        if r.returncode != 0:
            fail("farm slurm: " + r.stderr)
        chain = r.stdout.strip().splitlines()[-1]
        with open(os.path.join(out, "farm.json")) as f:
            plan = json.load(f)
        r = flurry_run("render", scene, "--frames", reference, "-q", *SIZE)
        if r.returncode != 0:
            fail("the single-machine render: " + r.stderr)

        print(f"1. {CHUNKS} chunks of {plan['frames']} frames through Slurm")
        submit(cluster, chain, out)
        check_complete(out, reference, plan["frames"])

        print(f"2. chunk {BROKEN} made to fail")
        frame = sabotage(out, plan)
        code, lines, resubmit = status(out)
        if code != 1 or not resubmits_broken(resubmit):
            fail(f"status after the sabotage (exit {code}) does not resubmit chunk {BROKEN} "
                 "alone:\n" + "\n".join(lines), out)
        encode = submit(cluster, resubmit, out)
        state = cluster.job_states(encode).get(encode, ("?", "?"))[0]
        if state != "CANCELLED" or os.path.exists(os.path.join(out, "clip.mp4")):
            fail(f"the encode job {encode} is {state} after a failed chunk, not CANCELLED", out)
        code, lines, resubmit = status(out)
        named = [l for l in lines if l.startswith(f"chunk {BROKEN} ") and " failed " in l]
        if code != 1 or not named or not resubmits_broken(resubmit):
            fail(f"status does not name chunk {BROKEN} as failed:\n" + "\n".join(lines), out)
        print("  " + named[0])

        print("3. the obstacle removed, the printed line run again")
        shutil.rmtree(frame)
        submit(cluster, resubmit, out)
        check_complete(out, reference, plan["frames"])
        print("PASSED: frames identical to one machine's, clip complete, the failed chunk "
              "named, resubmitted alone and the clip completed")


if __name__ == "__main__":
    main()
