# Sourced by the project's scripts: Debian's python3 first on PATH (a pyenv python3 would
# shadow it and catkin could not import its modules), line-buffered rosconsole.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:${PATH}
export ROSCONSOLE_STDOUT_LINE_BUFFERED=1
export PYTHONUNBUFFERED=1
FEL_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
FEL_BUILD="${FEL_BUILD:-${FEL_ROOT}/build}"
FEL_JOBS="${FEL_JOBS:-$(nproc)}"
export FEL_ROOT FEL_BUILD FEL_JOBS
export CCACHE_BASEDIR="$(dirname "${FEL_ROOT}")"
export CCACHE_DIR="${CCACHE_DIR:-/root/.ccache}"
# Without this, ccache hashes the working directory of every -g compile, so two checkouts of
# the repository (git worktrees side by side) never share a cached object.
export CCACHE_NOHASHDIR=1
