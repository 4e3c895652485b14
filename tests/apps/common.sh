# Helpers the app tests share (sourced).

# stop_and_kill PID TEST...: waits (up to about 10 s) until the command TEST
# holds while process PID is held still (SIGSTOP), then kills PID. Held
# still, it cannot be between the two renames of a new checkpoint when TEST
# looks, nor finish before it is killed.
stop_and_kill() {
  local pid=$1
  shift
  for _ in $(seq 200); do
    kill -STOP "$pid" 2> /dev/null
    "$@" && break
    kill -CONT "$pid" 2> /dev/null
    sleep 0.05
  done
  kill -9 "$pid" 2> /dev/null
  wait "$pid" 2> /dev/null
}

# has_checkpoints DIR [N]: DIR holds checkpoint.bin, and with N = 2 the
# previous generation too.
has_checkpoints() {
  [ -f "$1/checkpoint.bin" ] && { [ "${2:-1}" -lt 2 ] || [ -f "$1/checkpoint.prev.bin" ]; }
}

# cores_words: what provenance lines say of this process's cores (polydem's
# cores_text): "2 cores" ("1 core") when it may use all of the host's, else,
# under a binding (taskset, mpirun), "1 of 2 cores usable".
cores_words() {
  local usable host
  usable=$(nproc)
  host=$(getconf _NPROCESSORS_ONLN)
  if [ "$usable" -lt "$host" ]; then
    echo "$usable of $host cores usable"
  elif [ "$host" -eq 1 ]; then
    echo "1 core"
  else
    echo "$host cores"
  fi
}
