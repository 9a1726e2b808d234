# Example dask-jobqueue configuration for a pedcert study on a SLURM cluster (README "Studies").
# Nothing here is pedcert's own format: it is Dask's configuration (the "jobqueue.slurm" section of
# dask-jobqueue 0.8+). Copy it to ~/.config/dask/jobqueue.yaml (Dask reads every YAML file there) and
# adapt the site-specific lines (queue, account, prologue, paths). tests/unit/test_study.py reads this
# file into Dask's configuration and renders the job script; it submits nothing.
#
# One SLURM job = one node; on it one Dask worker process per core, each single-threaded: a pedcert
# run is one kernel thread (pedcert.study.runs runs its cases one after the other with threads=1), so
# a 64-core node runs 64 runs at a time and a 100-node allocation 6 400.
jobqueue:
  slurm:
    name: pedcert-worker
    cores: 64                  # site specific: cores of one node
    processes: 64              # = cores: one single-threaded worker per core
    # Memory of the job (SLURM --mem), split evenly between the workers: 256 GiB / 64 = 4 GiB each.
    # bench/bench_study.py measured a worker's peak resident memory at 178.6 MB at the run default
    # mesh (40 mm; the same for 0.8 and 8 ms runs, README "Studies"); 4 GiB leaves room for Dask's
    # own worker process and for finer meshes.
    memory: 256GiB
    walltime: "12:00:00"
    queue: compute             # site specific: the partition
    account: null              # site specific: -A ACCOUNT if the site wants one
    # Worker scratch (Dask's spill and lock files) on the node's local disk; the study's decks and
    # results go to the shared folder given as `pedcert study ... --out /shared/...`, not here.
    local-directory: $TMPDIR
    job-script-prologue:
      - module load python/3.11            # site specific
      - source /shared/venvs/pedcert/bin/activate   # the same pedcert on every node
      - export OMP_NUM_THREADS=1           # one kernel thread per run
    job-extra-directives:
      - --exclusive
    worker-extra-args:
      # leave before SLURM's walltime ends the job: the scheduler moves the worker's tasks elsewhere
      - --lifetime
      - 11h50m
      - --lifetime-stagger
      - 5m
    death-timeout: 120
