#!/usr/bin/env bash
# Runs a fel_sim study (random-search or sweep) on a Slurm cluster: a job array with one task
# per shard (fel_sim ... --shard K/N) and a merge job (fel_sim merge) that starts when every
# task has succeeded (afterok). The study directory holds the job scripts, the shards, the
# logs and, at the end, the merged result; --resume resubmits only the shards whose manifest
# is missing (a failed, cancelled or killed task) and the merge.
#
#   scripts/slurm/submit.sh random-search --method pit_fel,pit_fel_improved,vfel --generate 10000 --seed 7 \
#       --tasks 64 --cpus-per-task 2 --out study/
#   scripts/slurm/submit.sh sweep config/experiments/morita_5_2_load_step.yaml --x KEY=... --y KEY=... --tasks 8 --out sweep/
#   scripts/slurm/submit.sh --resume study/
#
# Options of this script (anywhere on the line; all others go to fel_sim):
#   --out DIR            the study directory (required; created)
#   --tasks N            shards = array tasks (default 16; Slurm's MaxArraySize is 1001 by default)
#   --cpus-per-task C    threads per task: sbatch --cpus-per-task and fel_sim --jobs (default 1)
#   --time T             sbatch --time of each task (default: the partition's)
#   --partition P        sbatch --partition
#   --sbatch ARG         one more sbatch argument for both jobs (repeatable), e.g. --sbatch=--account=abc
#   --fel-sim PATH       the fel_sim binary (default: $FEL_SIM, or build/fel_sim of this checkout); it
#                        and the study directory must be visible from the compute nodes
#   --resume DIR         resubmit the missing shards of the study in DIR, then the merge
#   --dry-run            write the job scripts and print the sbatch commands without submitting
# Relative paths on the fel_sim command line are relative to the directory this is run from;
# the jobs run there too (sbatch's default working directory).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"

die() { echo "submit.sh: $*" >&2; exit 2; }
usage() { sed -n '2,/^set -euo/p' "$0" | sed -e '$d' -e 's/^# \{0,1\}//'; }

fel_sim="${FEL_SIM:-${ROOT}/build/fel_sim}"
tasks=16 cpus=1 out="" resume="" dry=0 time_limit="" partition=""
extra=() sub="" args=()
while [ $# -gt 0 ]; do
  case "$1" in
    -h|--help) usage; exit 0 ;;
    --out|-o) [ $# -ge 2 ] || die "$1 needs a value"; out=$2; shift 2 ;;
    --out=*) out=${1#*=}; shift ;;
    --tasks) [ $# -ge 2 ] || die "$1 needs a value"; tasks=$2; shift 2 ;;
    --tasks=*) tasks=${1#*=}; shift ;;
    --cpus-per-task) [ $# -ge 2 ] || die "$1 needs a value"; cpus=$2; shift 2 ;;
    --cpus-per-task=*) cpus=${1#*=}; shift ;;
    --time) [ $# -ge 2 ] || die "$1 needs a value"; time_limit=$2; shift 2 ;;
    --time=*) time_limit=${1#*=}; shift ;;
    --partition) [ $# -ge 2 ] || die "$1 needs a value"; partition=$2; shift 2 ;;
    --partition=*) partition=${1#*=}; shift ;;
    --sbatch) [ $# -ge 2 ] || die "$1 needs a value"; extra+=("$2"); shift 2 ;;
    --sbatch=*) extra+=("${1#*=}"); shift ;;
    --fel-sim) [ $# -ge 2 ] || die "$1 needs a value"; fel_sim=$2; shift 2 ;;
    --fel-sim=*) fel_sim=${1#*=}; shift ;;
    --resume) [ $# -ge 2 ] || die "$1 needs a value"; resume=$2; shift 2 ;;
    --resume=*) resume=${1#*=}; shift ;;
    --dry-run) dry=1; shift ;;
    --shard|--shard=*|--jobs|--jobs=*|-j|--quiet|-q) die "$1 is set by submit.sh for each task" ;;
    *) if [ -z "${sub}" ]; then sub=$1; else args+=("$1"); fi; shift ;;
  esac
done

sbatch_cmd() {  # prints the job id of the submission "$@" (or a placeholder with --dry-run)
  if [ "${dry}" -eq 1 ]; then
    echo "[dry-run] sbatch $*" >&2
    echo "DRYRUN"
    return
  fi
  local id
  id=$(sbatch --parsable "$@") || die "sbatch $* failed"
  echo "${id%%;*}"
}

if [ -n "${resume}" ]; then
  [ -z "${sub}" ] || die "--resume DIR takes no fel_sim command: it is in DIR/study.env"
  dir="$(realpath -m "${resume}")"
  [ -f "${dir}/study.env" ] || die "${dir}/study.env: not a study directory of submit.sh"
  dry_now=${dry}
  # shellcheck disable=SC1091
  source "${dir}/study.env"
  dry=${dry_now}
else
  [ -n "${sub}" ] || { usage >&2; exit 2; }
  [ -n "${out}" ] || die "--out DIR (the study directory) is required"
  case "${sub}" in random-search|sweep) ;; *) die "'${sub}' is not a study subcommand (random-search or sweep)" ;; esac
  [[ "${tasks}" =~ ^[1-9][0-9]*$ ]] || die "--tasks must be a positive integer (got '${tasks}')"
  [[ "${cpus}" =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task must be a positive integer (got '${cpus}')"
  [ -x "${fel_sim}" ] || die "${fel_sim}: no fel_sim binary (build it: bash scripts/build.sh, or give --fel-sim)"
  fel_sim="$(realpath "${fel_sim}")"
  dir="$(realpath -m "${out}")"
  if [ -f "${dir}/study.env" ]; then die "${dir} already holds a study; use --resume ${out}, or another --out"; fi
  # Check the command before anything is written or queued: --check validates every option and
  # input (exit 2 naming a bad one), runs nothing and prints the study's size.
  check=$("${fel_sim}" "${sub}" "${args[@]+"${args[@]}"}" --check) || die "fel_sim ${sub} refused the command (above)"
  echo "${check}"
  mkdir -p "${dir}/shards" "${dir}/logs"
  workdir="$(pwd)"
  name="fel-${sub}-$(basename "${dir}")-$(printf '%s' "${dir}" | md5sum | cut -c1-6)"
  if [ "${sub}" = random-search ]; then result="${dir}/results.csv"; else result="${dir}/results"; fi
  sb_common=(--job-name="${name}" --chdir="${workdir}")
  [ -n "${partition}" ] && sb_common+=(--partition="${partition}")
  sb_common+=("${extra[@]+"${extra[@]}"}")
  {
    echo "# written by scripts/slurm/submit.sh; read by submit.sh --resume"
    declare -p sub args tasks cpus fel_sim dir workdir name result time_limit sb_common
  } > "${dir}/study.env"
  {
    echo "#!/bin/bash"
    echo "#SBATCH --cpus-per-task=${cpus}"
    echo "#SBATCH --output=${dir}/logs/shard-%a.out"
    [ -n "${time_limit}" ] && echo "#SBATCH --time=${time_limit}"
    echo "# One shard of the study: writes ${dir}/shards/shard-K-of-N.csv, then its .json manifest."
    echo "set -euo pipefail"
    printf 'exec %q %q' "${fel_sim}" "${sub}"
    printf ' %q' "${args[@]+"${args[@]}"}"
    printf ' --shard "${SLURM_ARRAY_TASK_ID}/%d" --jobs "${SLURM_CPUS_PER_TASK:-%d}" --quiet --out %q\n' \
      "${tasks}" "${cpus}" "${dir}/shards"
  } > "${dir}/shard.sbatch"
  {
    echo "#!/bin/bash"
    echo "#SBATCH --cpus-per-task=1"
    echo "#SBATCH --output=${dir}/logs/merge.out"
    echo "# Checks that the shards are one study, each exactly once, and writes the whole run's result."
    echo "set -euo pipefail"
    printf 'exec %q merge %q --out %q\n' "${fel_sim}" "${dir}/shards" "${result}"
  } > "${dir}/merge.sbatch"
fi

# The shards without a manifest: all of them for a new study.
missing=()
for ((k = 1; k <= tasks; ++k)); do
  f="$(printf '%s/shards/shard-%04d-of-%04d.json' "${dir}" "${k}" "${tasks}")"
  [ -f "${f}" ] || missing+=("${k}")
done

if [ -n "${resume}" ] && [ "${dry}" -eq 0 ] && command -v squeue >/dev/null; then
  queued=$(squeue -h --name="${name}" -o '%i' 2>/dev/null | tr '\n' ' ')
  [ -z "${queued// /}" ] || die "jobs of this study are still queued or running (${queued% }); wait for them, or scancel them first"
fi

if [ ${#missing[@]} -eq 0 ] && [ -n "${resume}" ] && [ -e "${result}" ]; then
  echo "study ${dir}: all ${tasks} shards are done and merged: ${result}"
  exit 0
fi

array_id=""
if [ ${#missing[@]} -gt 0 ]; then
  if [ ${#missing[@]} -eq "${tasks}" ]; then spec="1-${tasks}"; else spec=$(IFS=,; echo "${missing[*]}"); fi
  time_arg=()
  [ -n "${time_limit}" ] && time_arg=(--time="${time_limit}")
  array_id=$(sbatch_cmd --array="${spec}" "${sb_common[@]}" "${time_arg[@]+"${time_arg[@]}"}" "${dir}/shard.sbatch")
  dep=(--dependency="afterok:${array_id}" --kill-on-invalid-dep=yes)
else
  spec="" dep=()
fi
merge_id=$(sbatch_cmd "${dep[@]+"${dep[@]}"}" "${sb_common[@]}" "${dir}/merge.sbatch")
[ "${dry}" -eq 1 ] || echo "array=${array_id} tasks=${spec} merge=${merge_id}" >> "${dir}/jobs"

if [ "${sub}" = sweep ]; then report="${result}/ (the tables; cells.csv)"; else report="${result%.csv}_report.txt"; fi
[ "${dry}" -eq 0 ] || echo "dry run: nothing was submitted; the job scripts are in ${dir}"
if [ -n "${array_id}" ]; then
  echo "study ${dir}: fel_sim ${sub} in ${tasks} shards, ${cpus} CPU(s) each"
  echo "  submitted: job array ${array_id} (tasks ${spec}), merge job ${merge_id} when all of them succeed"
else
  echo "study ${dir}: all ${tasks} shards are done; submitted the merge job ${merge_id}"
fi
ids="${array_id:+${array_id},}${merge_id}"
echo "  follow:    squeue -j ${ids}      (task logs: ${dir}/logs/shard-K.out)"
echo "  progress:  ls ${dir}/shards/*.json | wc -l      (of ${tasks})"
echo "  result:    ${report}      (merge log: ${dir}/logs/merge.out)"
echo "  if a task fails or is cancelled (the merge is then cancelled too): $0 --resume ${dir}"
