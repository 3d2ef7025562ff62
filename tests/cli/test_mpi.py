#!/usr/bin/python3
"""One render over many processes (render/distributed.h) and renders that survive being stopped
(render/checkpoint.h), through `mpirun facet render` and `facet render --checkpoint/--resume`:

- the image (a PFM's bytes) is the one-process render's (1 and 2 threads) for mpirun -n 2 with 2
  threads, -n 3 and -n 4 with 1 (oversubscribed on this 2-core machine);
- a render killed (SIGKILL) after a checkpoint and resumed under mpirun -n 2 is the uninterrupted
  one, and so is an mpirun -n 3 render stopped by SIGTERM (sent to every rank, as schedulers do)
  and resumed in one process;
- a checkpoint of another render (other spp) or not a checkpoint at all is refused: exit 2, one line;
- `facet verify`'s sweep over 3 ranks prints the one-process report, and `facet fit` over several targets gives the same JSON files under mpirun -n 3 as in one process;
- a rank killed mid-render ends the job (non-zero, mpirun names the rank and the signal), a unit
  that fails on a rank ends it with one line naming the rank (FACET_TEST_FAIL_UNIT), and neither
  leaves an output file.

Skips (exit 77) where mpirun is absent.

usage: test_mpi.py FACET_BINARY
"""
import hashlib
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time

from cli_common import FACET, check, failures, one_line_error, run

SOURCE = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))

if not shutil.which("mpirun"):
    print("SKIP: mpirun is absent (scripts/setup.sh installs openmpi-bin)")
    sys.exit(77)
# Open MPI as root (containers, CI) and more ranks than cores.
env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_rmaps_base_oversubscribe="1")
# Under the sanitizers (scripts/test.sh sanitize): Open MPI's components are loaded with dlopen and
# unloaded by MPI_Finalize, so LeakSanitizer sees their allocations in no module and no
# suppression can name them; leaks are off for the ranks (every other test checks them), the
# address and undefined-behaviour checks stay on.
if "ASAN_OPTIONS" in env:
    env["ASAN_OPTIONS"] += ":detect_leaks=0"
tmp = tempfile.mkdtemp(prefix="facet-mpi-")
# The built-in furnace grid (the benchmark's spheres), 64 x 48 at 512 spp: 86 spp a pass, 6 passes, 3 bands
# of 16 rows, 0.25 s.
SIZE = ["--builtin", "furnace", "--width", "64", "--height", "48"]
SCENE = SIZE + ["--spp", "512"]
LONG = SIZE + ["--spp", "1024"]  # 12 passes: long enough to be stopped


def wait_for(path, proc):
    deadline = time.time() + 60
    while not os.path.exists(path) and time.time() < deadline and proc.poll() is None:
        time.sleep(0.002)


def own_env():
    """Each mpirun its own session folder: Open MPI 4's mpiruns started at the same moment race to
    create the same /tmp/ompi.HOST.UID ('mkdir ... File exists', orte_init fails)."""
    return dict(env, OMPI_MCA_orte_tmpdir_base=tempfile.mkdtemp(prefix="ompi-", dir=tmp))


def mpirun(n, *args, extra=(), **kw):
    return subprocess.run(["mpirun", "--oversubscribe", "-n", str(n), *extra, FACET, *args], capture_output=True, text=True, env=own_env(),
                          timeout=120, **kw)


def digest(path):
    return hashlib.sha1(open(path, "rb").read()).hexdigest() if os.path.exists(path) else None


ref = os.path.join(tmp, "ref.pfm")
r = run("render", *SCENE, "-j", "2", "--out", ref, "-q")
check("one process renders", r.returncode == 0 and digest(ref), r.stderr)
out = os.path.join(tmp, "one-thread.pfm")
run("render", *SCENE, "-j", "1", "--out", out, "-q")
check("one process, one thread: the same image", digest(out) == digest(ref))
for n, threads in ((2, 2), (3, 1), (4, 1)):
    out = os.path.join(tmp, f"n{n}t{threads}.pfm")
    r = mpirun(n, "render", *SCENE, "-j", str(threads), "--out", out)
    check(f"mpirun -n {n}, {threads} thread(s): the one-process image, bit for bit", r.returncode == 0 and digest(out) == digest(ref),
          r.stdout + r.stderr)
    if n == 3:
        check("rank 0 alone reports, naming the processes", r.stdout.count("facet render:") == 1 and "on 3 processes" in r.stdout, r.stdout)

# facet fit over several targets: one JSON each in --out DIR; under mpirun the targets are spread
# over the ranks and every JSON is the one-process one, byte for byte; rank 0 lists them in order.
brdfs = [os.path.join(SOURCE, "tests", "data", "brdf", n + ".brdf") for n in ("ward", "lambert_sampled", "blinnphong_normalised")]
one_dir, many_dir = os.path.join(tmp, "fit1"), os.path.join(tmp, "fit3")
r1 = run("fit", *brdfs, "--out", one_dir, "--bins", "100", "--starts", "2", "-j", "1", "-q")
r3 = mpirun(3, "fit", *brdfs, "--out", many_dir, "--bins", "100", "--starts", "2", "-j", "1", "-q")
same = r1.returncode == 0 and r3.returncode == 0 and all(
    open(os.path.join(one_dir, n + ".json")).read() == open(os.path.join(many_dir, n + ".json")).read()
    for n in ("ward", "lambert_sampled", "blinnphong_normalised"))
check("fit FILES --out DIR under mpirun -n 3: the one-process JSONs", same, r1.stderr + r3.stderr)
listed = [l.split(":")[0] for l in r3.stdout.strip().split("\n")]
check("... listed once, in the order given", listed == brdfs, r3.stdout)

# facet verify's sweep dealt out over 3 ranks: the same report, line for line (a few rows and
# furnace rows, small counts: the table, not the statistics, is what is compared).
VERIFY = ["verify", "--only", "roughness,metallic,metal", "--samples", "5000", "--pairs", "500", "--furnace-samples", "5000", "-q", "-j", "1"]
r1, r3 = run(*VERIFY), mpirun(3, *VERIFY)
check("verify under mpirun -n 3: the one-process report, line for line",
      r1.returncode == 0 and r3.returncode == 0 and "white furnace" in r1.stdout and r1.stdout == r3.stdout, r1.stdout[-300:] + r3.stdout[-300:] + r3.stderr)

# SIGKILL after the first checkpoint, resumed under mpirun -n 2.
ck, out = os.path.join(tmp, "kill.ckpt"), os.path.join(tmp, "kill.pfm")
p = subprocess.Popen([FACET, "render", *SCENE, "-j", "1", "--out", out, "--checkpoint", ck, "--checkpoint-passes", "1", "-q"])
wait_for(ck, p)
p.send_signal(signal.SIGKILL)
p.wait()
check("SIGKILL leaves a checkpoint and no image", os.path.exists(ck) and not os.path.exists(out))
r = mpirun(2, "render", *SCENE, "--out", out, "--resume", ck)
check("resumed under mpirun -n 2: the uninterrupted image", r.returncode == 0 and digest(out) == digest(ref) and "resumed at" in r.stdout,
      r.stdout + r.stderr)

# SIGTERM to every rank of an mpirun -n 3 render (after its first checkpoint): rank 0 writes one
# at the pass it stops at and exits non-zero; resumed in one process.
ck, out = os.path.join(tmp, "term.ckpt"), os.path.join(tmp, "term.pfm")
mp = subprocess.Popen(["mpirun", "--oversubscribe", "-n", "3", FACET, "render", *LONG, "-j", "1", "--out", out, "--checkpoint", ck,
                       "--checkpoint-passes", "1", "-q"], env=own_env(), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
wait_for(ck, mp)
subprocess.run(["pkill", "-TERM", "-f", f"^{FACET} render .*{out}"])  # this render's ranks only: other tests run beside this one
mp.communicate(timeout=60)
check("SIGTERM: a checkpoint, exit non-zero", os.path.exists(ck) and mp.returncode != 0, str(mp.returncode))
ref_long = os.path.join(tmp, "ref-long.pfm")
run("render", *LONG, "--out", ref_long, "-q")
r = run("render", *LONG, "--out", out, "--resume", ck)
check("resumed in one process: the uninterrupted image", r.returncode == 0 and digest(out) == digest(ref_long) and "resumed at" in r.stdout,
      r.stdout + r.stderr)

# Checkpoints of another render, or not checkpoints, are refused.
r = run("render", *SIZE, "--spp", "128", "--out", out, "--resume", ck)
check("another render's checkpoint: exit 2, one line naming what differs",
      r.returncode == 2 and one_line_error(r) and "a checkpoint of another render: its spp is '1024', this render's '128'" in r.stderr, r.stderr)
bogus = os.path.join(tmp, "bogus.ckpt")
open(bogus, "w").write("not a checkpoint")
r = run("render", *SCENE, "--out", out, "--resume", bogus)
check("not a checkpoint: exit 2, one line", r.returncode == 2 and one_line_error(r) and "not a facet render checkpoint" in r.stderr, r.stderr)
# The fault paths under mpirun, side by side (each ends in mpirun's teardown, a second or two of
# waiting): a checkpoint rank 0 cannot read, a rank killed mid-render, a unit that fails.
def popen_mpirun(n, *args, extra=()):
    return subprocess.Popen(["mpirun", "--oversubscribe", "-n", str(n), *extra, FACET, *args], env=own_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)


dead, failed, ck = os.path.join(tmp, "dead.pfm"), os.path.join(tmp, "failed.pfm"), os.path.join(tmp, "dead.ckpt")
bad_resume = popen_mpirun(2, "render", *SCENE, "--out", os.path.join(tmp, "bogus.pfm"), "--resume", bogus)
killed = popen_mpirun(3, "render", *LONG, "-j", "1", "--out", dead, "--checkpoint", ck, "--checkpoint-passes", "1", "-q")
failing = popen_mpirun(3, "render", *SCENE, "-j", "1", "--out", failed, "-q", extra=("-x", "FACET_TEST_FAIL_UNIT=2"))
wait_for(ck, killed)  # rendering
ranks = subprocess.run(["pgrep", "-f", f"^{FACET} render .*{dead}"], capture_output=True, text=True).stdout.split()
if len(ranks) >= 2:
    os.kill(int(sorted(ranks, key=int)[-1]), signal.SIGKILL)
_, err = bad_resume.communicate(timeout=60)
check("a checkpoint rank 0 cannot read, under mpirun: one line from rank 0",
      bad_resume.returncode != 0 and err.count("facet: error:") == 1 and "not a facet render checkpoint" in err, err)
_, err = killed.communicate(timeout=60)
check("a rank killed: the job ends non-zero, naming the rank and the signal, no image",
      killed.returncode != 0 and "rank" in err and "signal 9" in err and not os.path.exists(dead), f"{killed.returncode} {err}")
_, err = failing.communicate(timeout=60)
lines = [l for l in err.split("\n") if l.startswith("facet:")]
check("a unit that fails: one line naming the rank, non-zero, no image",
      failing.returncode != 0 and len(lines) == 1 and lines[0].startswith("facet: error: rank ") and "FACET_TEST_FAIL_UNIT" in lines[0]
      and not os.path.exists(failed), err)

shutil.rmtree(tmp, ignore_errors=True)
print("mpi: " + ("all checks passed" if not failures else f"{len(failures)} failed"))
sys.exit(1 if failures else 0)
