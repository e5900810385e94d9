#!/bin/bash
# A `carrt bench` sweep over a Slurm allocation (docs/cluster.md):
#   sbatch tools/slurm/carrt-bench.sbatch SUITE.json OUT_DIR [more carrt bench options]
# One MPI rank per node; each rank runs one job per allocated CPU (--jobs), rank 0
# also journals and writes OUT_DIR (on a file system every node sees). A sweep that
# was cancelled, pre-empted or lost a node continues from its journal: submit the
# same command again (the script adds --resume when OUT_DIR holds a journal).
#SBATCH --job-name=carrt-bench
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=16
#SBATCH --time=12:00:00
#SBATCH --output=carrt-bench-%j.out
#SBATCH --requeue
set -euo pipefail

suite=${1:?usage: sbatch carrt-bench.sbatch SUITE.json OUT_DIR [options]}
out=${2:?usage: sbatch carrt-bench.sbatch SUITE.json OUT_DIR [options]}
shift 2
carrt=${CARRT:-carrt}  # the installed binary, or export CARRT=/path/to/build/tools/carrt

resume=()
[ -f "$out/journal.jsonl" ] && resume=(--resume)

# One job per CPU and one thread per job: the sweep's results do not depend on
# how many nodes ran it. --kill-on-bad-exit: a rank that dies ends the step at
# once (rank 0 reports it) instead of leaving the others waiting.
srun --kill-on-bad-exit=1 --cpu-bind=none \
  "$carrt" bench "$suite" --out "$out" --jobs "${SLURM_CPUS_PER_TASK:-1}" --threads-per-job 1 \
  --no-progress --mpi "${resume[@]}" "$@"
