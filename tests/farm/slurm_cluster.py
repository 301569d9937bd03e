"""A single-node Slurm for the farm tests, from Debian's packages, without systemd.

Everything lives in one temporary folder: munged with its own key, socket, pid, seed and log;
slurmctld and slurmd with their own slurm.conf (SLURM_CONF), state, spool, pid and log files,
on two free ports, so that two test runs never share a daemon. The daemons run in the
foreground (-F, -D) as children of the test, which stops them by their process ids when it
ends, also on failure (the context manager's exit).

Measured on the CI machine kind (Debian 12, Slurm 22.05.8), and why each line of the
configuration is there:
- proctrack/linuxproc and task/none need no cgroups (containers have none to delegate);
- without accounting `sacct` refuses, so jobcomp/filetxt logs each job's end state and exit
  code, and `scontrol -o show job` tells the live ones;
- an afterok job stays pending for ever after a failed task unless kill_invalid_depend;
- MailProg=/bin/true silences an error about a missing mailer;
- batch_sched_delay=0,sched_min_interval=0 start a 4-task array plus its dependent job in
  about 5 s instead of tens of seconds.
"""
import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time

PACKAGES = "slurmctld slurmd slurm-client munge"
# ctest's SKIP_RETURN_CODE for the farm tests: reported as skipped, never as passed.
SKIP = 77
# Seconds the daemons have to answer once started: slurmctld reads its state and opens its
# port in about a second here; 30 leaves room for a loaded CI machine.
STARTUP_S = 30
# Seconds a daemon has to exit after SIGTERM before it is killed.
STOP_S = 10


class ClusterError(RuntimeError):
    pass


def missing_tools():
    """The daemons and clients the cluster needs that this machine lacks."""
    tools = ["munged", "mungekey", "slurmctld", "slurmd", "sbatch", "scontrol", "squeue"]
    return [t for t in tools if shutil.which(t, path=os.environ.get("PATH", "") +
                                             ":/usr/sbin:/sbin") is None]


def skip_reason():
    """Why this machine cannot run the cluster, or None. The daemons run as SlurmUser=root."""
    if os.geteuid() != 0:
        return "the test Slurm runs its daemons as root (SlurmUser=root); run ctest as root"
    missing = missing_tools()
    if missing:
        return ("missing " + ", ".join(missing) + "; install the Debian packages " + PACKAGES +
                " (./flurry test does)")
    return None


def free_port():
    """A TCP port no one listens on now (the kernel's choice for port 0)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def node_line():
    """This machine's NodeName line as slurmd measures it: the name is `hostname -s`, which
    slurmd matches against the configuration, and the CPUs, sockets and memory are the box's."""
    out = subprocess.run(["slurmd", "-C"], capture_output=True, text=True, check=True).stdout
    words = out.splitlines()[0].split()
    # No RealMemory: a node that reports less memory than it is configured with is drained,
    # and the jobs ask for none (select/cons_tres with CR_Core schedules cores only).
    words = [w for w in words if not w.startswith("RealMemory=")]
    return " ".join(words) + " NodeAddr=127.0.0.1 State=UNKNOWN"


def slurm_conf(root, ports, partition):
    host = socket.gethostname().split(".")[0]
    lines = [
        "ClusterName=flurrytest",
        f"SlurmctldHost={host}(127.0.0.1)",
        f"SlurmctldPort={ports[0]}",
        f"SlurmdPort={ports[1]}",
        "SlurmUser=root",
        "SlurmdUser=root",
        "AuthType=auth/munge",
        "CredType=cred/munge",
        f"AuthInfo=socket={root}/munge/munge.socket",
        f"StateSaveLocation={root}/state",
        f"SlurmdSpoolDir={root}/spool",
        f"SlurmctldPidFile={root}/slurmctld.pid",
        f"SlurmdPidFile={root}/slurmd.pid",
        f"SlurmctldLogFile={root}/log/slurmctld.log",
        f"SlurmdLogFile={root}/log/slurmd.log",
        "ProctrackType=proctrack/linuxproc",
        "TaskPlugin=task/none",
        "JobAcctGatherType=jobacct_gather/none",
        "AccountingStorageType=accounting_storage/none",
        "JobCompType=jobcomp/filetxt",
        f"JobCompLoc={root}/log/jobcomp.log",
        "DependencyParameters=kill_invalid_depend",
        "MailProg=/bin/true",
        "MpiDefault=none",
        "ReturnToService=2",
        "SelectType=select/cons_tres",
        "SelectTypeParameters=CR_Core",
        "SchedulerParameters=batch_sched_delay=0,sched_min_interval=0",
        "SlurmctldTimeout=30",
        "SlurmdTimeout=30",
        "InactiveLimit=0",
        "MinJobAge=300",
        "KillWait=5",
        node_line(),
        f"PartitionName={partition} Nodes=ALL Default=YES MaxTime=INFINITE State=UP",
    ]
    return "\n".join(lines) + "\n"


class SlurmCluster:
    """with SlurmCluster() as c: c.env is the environment for sbatch, squeue and flurry."""

    def __init__(self, partition="flurry"):
        self.partition = partition
        self.root = None
        self.env = None
        self.daemons = []  # (name, Popen), in start order

    def __enter__(self):
        try:
            self._start()
        except BaseException:
            self.stop()
            raise
        return self

    def __exit__(self, *exc):
        self.stop()
        return False

    def _start(self):
        # /tmp's own folder is 0700; the munge socket's folder must be 0755 and its parents
        # traversable, for munged to accept it and slurmstepd to reach it.
        self.root = tempfile.mkdtemp(prefix="flurry-slurm-")
        os.chmod(self.root, 0o755)
        for d in ("munge", "state", "spool", "log"):
            os.makedirs(os.path.join(self.root, d), mode=0o755)
        os.chmod(os.path.join(self.root, "munge"), 0o755)
        conf = os.path.join(self.root, "slurm.conf")
        with open(conf, "w") as f:
            f.write(slurm_conf(self.root, (free_port(), free_port()), self.partition))
        self.env = dict(os.environ, SLURM_CONF=conf)
        self.env["PATH"] = self.env.get("PATH", "") + ":/usr/sbin:/sbin"
        self._start_munge()
        self._spawn("slurmctld", ["slurmctld", "-D", "-i"])
        self._wait_for(lambda: self.run(["scontrol", "ping"], check=False).returncode == 0,
                       "slurmctld to answer `scontrol ping`", "slurmctld.log")
        self._spawn("slurmd", ["slurmd", "-D"])
        self._wait_for(self._node_idle, "the node to be idle in `sinfo`", "slurmd.log")

    def _start_munge(self):
        m = os.path.join(self.root, "munge")
        key = os.path.join(m, "munge.key")
        subprocess.run(["mungekey", "--create", "--keyfile", key], check=True,
                       capture_output=True)
        os.chmod(key, 0o600)
        self._spawn("munged", ["munged", "--foreground", "--force", "--socket",
                               os.path.join(m, "munge.socket"), "--key-file", key,
                               "--pid-file", os.path.join(m, "munged.pid"),
                               "--seed-file", os.path.join(m, "munged.seed"),
                               "--log-file", os.path.join(self.root, "log", "munged.log")])
        self._wait_for(lambda: os.path.exists(os.path.join(m, "munge.socket")),
                       "munged's socket", "munged.log")

    def _spawn(self, name, argv):
        log = open(os.path.join(self.root, "log", name + ".out"), "w")
        p = subprocess.Popen(argv, env=self.env, stdout=log, stderr=subprocess.STDOUT,
                             start_new_session=True)
        log.close()
        self.daemons.append((name, p))

    def _node_idle(self):
        out = self.run(["sinfo", "-h", "-o", "%t"], check=False).stdout.split()
        return out == ["idle"]

    def _wait_for(self, ready, what, log):
        deadline = time.monotonic() + STARTUP_S
        while time.monotonic() < deadline:
            for name, p in self.daemons:
                if p.poll() is not None:
                    raise ClusterError(f"{name} exited with status {p.returncode} while "
                                       f"waiting for {what}:\n{self.log_tail(name + '.out')}"
                                       f"\n{self.log_tail(log)}")
            if ready():
                return
            time.sleep(0.1)
        raise ClusterError(f"no {what} after {STARTUP_S} s:\n{self.log_tail(log)}")

    def log_tail(self, name, lines=30):
        path = os.path.join(self.root, "log", name)
        if not os.path.exists(path):
            return f"({path} was not written)"
        with open(path, errors="replace") as f:
            return f"--- {path}:\n" + "".join(f.readlines()[-lines:])

    def run(self, argv, check=True, **kw):
        """A Slurm client (or any command) with SLURM_CONF set; its output captured."""
        r = subprocess.run(argv, env=self.env, capture_output=True, text=True, **kw)
        if check and r.returncode != 0:
            raise ClusterError(f"{' '.join(argv)} exited with {r.returncode}:\n{r.stdout}"
                               f"{r.stderr}")
        return r

    def stop(self):
        """Cancels what is left and stops the daemons, newest first, by their process ids."""
        if self.daemons and self.daemons[-1][0] == "slurmd":
            self.run(["scancel", "--full", "--user", "root"], check=False, timeout=STOP_S)
        for name, p in reversed(self.daemons):
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
                try:
                    p.wait(STOP_S)
                except subprocess.TimeoutExpired:
                    p.kill()
                    p.wait()
        self.daemons = []
        if self.root and not os.environ.get("FLURRY_KEEP_SLURM"):
            shutil.rmtree(self.root, ignore_errors=True)

    # Job queries. Without accounting, a job's state comes from scontrol while slurmctld
    # remembers it (MinJobAge) and from the jobcomp log once it ended.

    def job_states(self, job_id):
        """{task id or job id: (state, exit code)} of a job and, for an array, its tasks."""
        states = {}
        r = self.run(["scontrol", "-o", "show", "job", str(job_id)], check=False)
        for line in r.stdout.splitlines():
            fields = dict(w.split("=", 1) for w in line.split() if "=" in w)
            key = fields.get("ArrayTaskId", fields.get("JobId"))
            states[key] = (fields.get("JobState"), fields.get("ExitCode"))
        return states

    def wait_for_jobs(self, job_ids, timeout):
        """Waits until none of the jobs is pending, configuring, running or completing."""
        live = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED"}
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            states = {}
            for j in job_ids:
                states.update({(j, k): v for k, v in self.job_states(j).items()})
            if states and not any(s in live for s, _ in states.values()):
                return states
            time.sleep(0.25)
        raise ClusterError(f"jobs {job_ids} still running after {timeout} s: {states}\n"
                           + self.log_tail("slurmctld.log"))

    def wait_idle(self, timeout):
        """Waits until the queue is empty: every job ended (or was cancelled)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            queue = self.run(["squeue", "-h", "-o", "%i %T %r"]).stdout.strip()
            if not queue:
                return
            time.sleep(0.25)
        raise ClusterError(f"jobs still queued after {timeout} s:\n{queue}\n"
                           + self.log_tail("slurmctld.log"))

    def shell(self, command, cwd=None):
        """A command line (as `flurry farm` prints them) run by bash with SLURM_CONF set."""
        return self.run(["bash", "-c", command], cwd=cwd)

    def jobcomp(self):
        """The jobcomp log's records, each a dict of its fields (JobId, JobState, ExitCode...)."""
        path = os.path.join(self.root, "log", "jobcomp.log")
        if not os.path.exists(path):
            return []
        with open(path) as f:
            return [dict(w.split("=", 1) for w in line.split() if "=" in w) for line in f]


@contextlib.contextmanager
def cluster_or_skip():
    reason = skip_reason()
    if reason:
        print("SKIPPED: " + reason, flush=True)
        raise SystemExit(SKIP)
    # A SIGTERM (ctest's timeout, a Ctrl-C'd make) ends the test through the context managers,
    # which stop the daemons; Python's default would leave them running.
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))
    with SlurmCluster() as c:
        yield c
