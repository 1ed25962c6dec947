#!/usr/bin/env bash
# A one-node SLURM cluster on localhost, the tiny sweep through snakemake-executor-plugin-slurm,
# and a check that its collected dataset equals a local run of the same workflow; then a second
# SLURM run in which one sweep_batch job is cancelled with scancel mid-run: the workflow must
# report it (status CANCELLED, non-zero exit) and the rerun must complete it, with the same
# sweep.nc as the local run.
#
#   tools/slurm_local.sh            (as root; `make test-slurm` installs the apt packages first)
#
# Exit status: 0 = both SLURM runs match the local run; 1 = one ran and is wrong (or failed);
# 77 = it cannot run on this machine (not root, packages missing, a foreign SLURM/munge setup,
# the daemons did not come up) -- the reason is printed. Only the daemons this script started
# are stopped, by their PIDs, and only the slurm.conf it wrote is removed. KEEP_WORK=1 keeps the
# work folder (logs, both results) after a pass.
#
# Facts this setup relies on (found in a trial of exactly this setup):
#  * no slurmdbd, so `sacct` knows nothing: the plugin polls `squeue` (--slurm-status-command),
#    which needs finished jobs kept for MinJobAge >= 300 s;
#  * the job-step plugin clears SLURM_CONF inside jobs, so the config lives at /etc/slurm/slurm.conf;
#  * munged wants its socket folder at mode 711;
#  * Snakemake stops on SIGINT, not on SIGTERM.
set -uo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="$ROOT/.venv/bin"
CONF=/etc/slurm/slurm.conf
MARK="# written by bondwave tools/slurm_local.sh"
MUNGE_SOCKET_DIR=/run/munge
TINY_CONFIG="$ROOT/tests/data/tiny/config.yaml"
TINY_SWEEP="$ROOT/tests/data/tiny/sweeps/tiny.yaml"   # 8 points; one SLURM job per batch of points
TARGET_REL="tiny_sweep/sweep.nc"     # the collected dataset, relative to the results folder
WORK=""                              # made once the machine is known to be able to run it
STARTED=()                           # "name:pid" of every daemon started here
SMK_PID=""                           # the backgrounded Snakemake of the scancel run, while it runs
WROTE_CONF=0
PASSED=0                             # the work folder is kept for inspection unless the check passed

say() { printf '[slurm_local] %s\n' "$*"; }
cannot() { say "CANNOT RUN: $*"; exit 77; }

cleanup() {
    local i name pid
    if [[ -n $SMK_PID ]] && kill -0 "$SMK_PID" 2>/dev/null; then
        kill -INT "$SMK_PID" 2>/dev/null; wait "$SMK_PID" 2>/dev/null
    fi
    for ((i = ${#STARTED[@]} - 1; i >= 0; i--)); do
        name="${STARTED[i]%%:*}"; pid="${STARTED[i]##*:}"
        if kill -0 "$pid" 2>/dev/null; then
            kill -TERM "$pid" 2>/dev/null
            for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
            kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
            say "stopped $name (pid $pid)"
        fi
    done
    if ((WROTE_CONF)) && [[ -f $CONF ]] && head -1 "$CONF" | grep -qF "$MARK"; then
        rm -f "$CONF"
    fi
    if [[ -n $WORK ]]; then
        if ((PASSED)) && [[ -z ${KEEP_WORK:-} ]]; then rm -rf "$WORK"; else say "work folder kept: $WORK"; fi
    fi
}
trap cleanup EXIT
trap 'exit 1' INT TERM

# ---- can this machine run it? --------------------------------------------------------------
[[ $(id -u) -eq 0 ]] || cannot "needs root (it starts munged, slurmctld and slurmd and writes $CONF)"
"$ROOT/tools/apt_ensure.sh" munged=munge slurmctld=slurmctld slurmd=slurmd sbatch=slurm-client \
    squeue=slurm-client sinfo=slurm-client || cannot "the SLURM and munge packages are not installed"
for c in munged slurmctld slurmd sbatch squeue sinfo setpriv; do
    command -v "$c" >/dev/null || cannot "'$c' not found: apt-get install -y slurm-wlm munge"
done
[[ -x $BIN/snakemake ]] || cannot "$BIN/snakemake missing: run 'make venv' first"
"$BIN/python" -c "import snakemake_executor_plugin_slurm" 2>/dev/null \
    || cannot "snakemake-executor-plugin-slurm is not installed in .venv: run 'make venv'"
[[ -f /etc/munge/munge.key ]] || cannot "/etc/munge/munge.key missing (reinstall the munge package)"
if [[ -e $CONF ]] && ! head -1 "$CONF" | grep -qF "$MARK"; then
    cannot "$CONF exists and was not written by this script; not overwriting a real SLURM setup"
fi
if pgrep -x slurmctld >/dev/null || pgrep -x slurmd >/dev/null; then
    cannot "a slurmctld/slurmd is already running; this script only manages daemons it starts"
fi

# ---- munged ---------------------------------------------------------------------------------
WORK="$(mktemp -d /tmp/bondwave-slurm.XXXXXX)"
t_start=$(date +%s%N)
if munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
    say "using the munged already running (not ours, left alone)"
else
    install -d -o munge -g munge -m 711 "$MUNGE_SOCKET_DIR"
    setpriv --reuid=munge --regid=munge --init-groups \
        munged --foreground --log-file="$WORK/munged.log" --pid-file="$MUNGE_SOCKET_DIR/munged.pid" \
        >/dev/null 2>&1 &
    STARTED+=("munged:$!")
    for _ in $(seq 50); do munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break; sleep 0.1; done
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 || { cat "$WORK/munged.log" 2>/dev/null; cannot "munged did not start"; }
    say "munged up (pid ${STARTED[-1]##*:})"
fi

# ---- slurm.conf: one node, this host, all its cores --------------------------------------------
HOST="$(hostname -s)"
NODE="$(slurmd -C | head -1 | sed -E 's/ UpTime=.*//')"     # NodeName=<host> CPUs=... RealMemory=...
mkdir -p "$WORK/state" "$WORK/spool" "$(dirname "$CONF")"
cat >"$CONF" <<EOF
$MARK (removed when it ends)
ClusterName=bondwave
SlurmctldHost=$HOST(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=$WORK/state
SlurmdSpoolDir=$WORK/spool
SlurmctldPidFile=$WORK/slurmctld.pid
SlurmdPidFile=$WORK/slurmd.pid
SlurmctldLogFile=$WORK/slurmctld.log
SlurmdLogFile=$WORK/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU_Memory
ReturnToService=2
MpiDefault=none
# squeue is the plugin's only source of job states here: keep finished jobs visible for 5 min.
MinJobAge=300
$NODE NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=main Nodes=$HOST Default=YES MaxTime=INFINITE State=UP
EOF
WROTE_CONF=1

slurmctld -D -f "$CONF" >"$WORK/slurmctld.out" 2>&1 &
STARTED+=("slurmctld:$!")
slurmd -D -f "$CONF" >"$WORK/slurmd.out" 2>&1 &
STARTED+=("slurmd:$!")
state=""
for _ in $(seq 150); do
    state="$(sinfo -h -n "$HOST" -o %T 2>/dev/null | head -1)"
    [[ $state == idle ]] && break
    sleep 0.2
done
if [[ $state != idle ]]; then
    tail -n 20 "$WORK"/slurmctld.log "$WORK"/slurmd.log 2>/dev/null
    cannot "the one-node cluster did not come up (node state '${state:-none}')"
fi
ds=$((($(date +%s%N) - t_start) / 100000000))
say "cluster up in $((ds / 10)).$((ds % 10)) s: node $HOST idle; slurmctld pid ${STARTED[-2]##*:}, slurmd pid ${STARTED[-1]##*:}"

# ---- the same tiny study, on SLURM and locally ------------------------------------------------
config_for() {   # config_for NAME -> the tiny config with the tiny sweep, writing to $WORK/NAME/results
    mkdir -p "$WORK/$1"
    sed -e "s#^results:.*#results: $WORK/$1/results#" \
        -e "s#^paper_configs:.*#paper_configs: $ROOT/tests/data/tiny/paper#" "$TINY_CONFIG" >"$WORK/$1/config.yaml"
    echo "sweeps: [\"$TINY_SWEEP\"]" >>"$WORK/$1/config.yaml"
    echo "$WORK/$1/config.yaml"
}
cd "$ROOT"
slurm_cfg="$(config_for slurm)"
local_cfg="$(config_for local)"

# --slurm-no-account: this cluster has no accounting, so there is no account to guess.
say "SLURM run: snakemake --workflow-profile workflow/profiles/slurm (log: $WORK/slurm.log)"
t0=$(date +%s)
timeout -s INT 900 "$BIN/snakemake" --workflow-profile workflow/profiles/slurm \
    --slurm-status-command squeue --slurm-init-seconds-before-status-checks 2 --slurm-no-account \
    --slurm-logdir "$WORK/slurm-logs" --configfile="$slurm_cfg" "$WORK/slurm/results/$TARGET_REL" \
    >"$WORK/slurm.log" 2>&1
rc=$?
t1=$(date +%s)
if ((rc != 0)); then
    tail -n 40 "$WORK/slurm.log"
    say "FAIL: the SLURM run exited with $rc after $((t1 - t0)) s (logs in $WORK)"
    exit 1
fi
njobs="$(grep -c 'Submitted batch job\|has been submitted with SLURM jobid' "$WORK/slurm.log" || true)"
say "SLURM run done in $((t1 - t0)) s ($njobs jobs submitted to SLURM)"
((njobs > 0)) || { say "FAIL: no job went through SLURM"; exit 1; }

say "local run: snakemake --cores all"
timeout -s INT 600 "$BIN/snakemake" --cores all --configfile="$local_cfg" "$WORK/local/results/$TARGET_REL" \
    >"$WORK/local.log" 2>&1 || { tail -n 40 "$WORK/local.log"; say "FAIL: the local run failed"; exit 1; }

if ! "$BIN/python" "$ROOT/tools/same_dataset.py" --folders "$WORK/slurm" "$WORK/local" \
        "$WORK/slurm/results/$TARGET_REL" "$WORK/local/results/$TARGET_REL"; then
    say "FAIL: SLURM and local $TARGET_REL differ (runs kept in $WORK)"
    echo "slurm: 0 passed, 1 failed"
    exit 1
fi
say "PASS 1/2: SLURM and local $TARGET_REL are identical (SLURM wall time $((t1 - t0)) s)"

# ---- a sweep_batch job cancelled with scancel mid-run: reported, and the rerun completes it ------
cancel_cfg="$(config_for cancel)"
slurm_cancel() {   # slurm_cancel LOGNAME: the SLURM run of the cancel folder
    timeout -s INT 900 "$BIN/snakemake" --workflow-profile workflow/profiles/slurm \
        --slurm-status-command squeue --slurm-init-seconds-before-status-checks 2 --slurm-no-account \
        --slurm-logdir "$WORK/slurm-logs-$1" --configfile="$cancel_cfg" "$WORK/cancel/results/$TARGET_REL" \
        >"$WORK/$1.log" 2>&1
}
fail2() { say "FAIL: $*"; echo "slurm: 1 passed, 1 failed"; exit 1; }
say "scancel run: a sweep_batch job is cancelled once it runs (log: $WORK/cancel.log)"
t0=$(date +%s)
slurm_cancel cancel &
SMK_PID=$!
victim=""
for _ in $(seq 1200); do             # the comment the plugin gives a job: rule_<rule>_wildcards_...
    victim="$(squeue -h -t RUNNING -o '%i %k' 2>/dev/null | awk '$2 ~ /^rule_sweep_batch/ {print $1; exit}')"
    [[ -n $victim ]] && break
    kill -0 "$SMK_PID" 2>/dev/null || break
    sleep 0.5
done
[[ -n $victim ]] || { tail -n 40 "$WORK/cancel.log"; fail2 "no sweep_batch job was seen running"; }
sleep 3                              # mid-run: the batch's points take tens of seconds
scancel "$victim"
say "scancel $victim ($(date +%T)); waiting for Snakemake to report it"
wait "$SMK_PID"
rc=$?
SMK_PID=""
((rc != 0)) || fail2 "the workflow exited 0 although its job $victim was cancelled"
grep -q "SLURM-job '$victim' failed, SLURM status is: 'CANCELLED'" "$WORK/cancel.log" \
    || { tail -n 40 "$WORK/cancel.log"; fail2 "the workflow did not report job $victim as CANCELLED"; }
[[ ! -e $WORK/cancel/results/$TARGET_REL ]] || fail2 "$TARGET_REL exists after a cancelled batch"
say "reported: $(grep -o "SLURM-job '$victim' failed, SLURM status is: 'CANCELLED'" "$WORK/cancel.log" | head -1) (exit $rc)"
say "rerun of the same command (log: $WORK/cancel-rerun.log)"
slurm_cancel cancel-rerun || { tail -n 40 "$WORK/cancel-rerun.log"; fail2 "the rerun after scancel failed"; }
t1=$(date +%s)
redone="$(grep -c 'has been submitted with SLURM jobid\|Submitted batch job' "$WORK/cancel-rerun.log" || true)"
if "$BIN/python" "$ROOT/tools/same_dataset.py" --folders "$WORK/cancel" "$WORK/local" \
        "$WORK/cancel/results/$TARGET_REL" "$WORK/local/results/$TARGET_REL"; then
    say "PASS 2/2: after scancel and a rerun ($redone SLURM jobs redone), $TARGET_REL equals the local run ($((t1 - t0)) s)"
    echo "slurm: 2 passed, 0 failed"
    PASSED=1
    exit 0
fi
fail2 "after scancel and a rerun, $TARGET_REL differs from the local run (runs kept in $WORK)"
