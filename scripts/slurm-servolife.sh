#!/usr/bin/env bash
# A Slurm batch script for one servolife run over several nodes (docs/running.md "Running on a
# cluster"). Submit from the repository root after building with -DSERVOLIFE_MPI=ON:
#   sbatch scripts/slurm-servolife.sh configs/uq-baseline.toml out/uq-cluster [more run options]
# One MPI rank per node, every core of the node in that rank's oneTBB pipeline. Rank 0
# merges the batches in order and writes DIR/summary.json (identical to a one-process run)
# and DIR/checkpoint.bin every CHECKPOINT_EVERY samples; when the job is stopped (time
# limit: Slurm sends SIGTERM first, see --signal below) or a node fails, resubmit with
#   sbatch scripts/slurm-servolife.sh --resume out/uq-cluster
#SBATCH --job-name=servolife
#SBATCH --nodes=4
#SBATCH --ntasks-per-node=1
#SBATCH --cpus-per-task=32
#SBATCH --time=02:00:00
#SBATCH --signal=TERM@120
#SBATCH --output=servolife-%j.log
set -euo pipefail

binary=${SERVOLIFE_BINARY:-build/servolife}
checkpoint_every=${CHECKPOINT_EVERY:-1000000}

if [ "${1:-}" = "--resume" ]; then
  dir=${2:?usage: slurm-servolife.sh --resume DIR [run options]}
  shift 2
  args=(run --resume "$dir" --checkpoint-every "$checkpoint_every" "$@")  # keep checkpointing
else
  config=${1:?usage: slurm-servolife.sh CONFIG DIR [run options]}
  dir=${2:?usage: slurm-servolife.sh CONFIG DIR [run options]}
  shift 2
  args=(run "$config" --out "$dir" --checkpoint-every "$checkpoint_every" "$@")
fi

# srun starts the ranks (PMIx); mpirun works the same: mpirun -np "$SLURM_NNODES" ...
srun --cpu-bind=none "$binary" "${args[@]}" --threads "${SLURM_CPUS_PER_TASK:-0}"
