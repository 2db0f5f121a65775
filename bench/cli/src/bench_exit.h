/*
 * bench_exit.h - the exit codes of hugbench (bench/cli private).  Every
 * subcommand returns one; a run's outcome (bench_session_run()'s SES_E* status,
 * hug/bench_session.h) becomes one in cli_exit_code() (run_options.h); the
 * help texts (CLI_EXIT_CODES_HELP) describe them.
 */
#ifndef HUG_BENCH_EXIT_H
#define HUG_BENCH_EXIT_H

enum {
  BENCH_EXIT_OK = 0,         /* success */
  BENCH_EXIT_FAIL = 1,       /* the run failed (numeric failure, condition not reached, a
                                Modbus PAUSE longer than --max-pause) */
  BENCH_EXIT_USAGE = 2,      /* bad command line */
  BENCH_EXIT_INPUT = 3,      /* a vehicle file or script is missing or malformed */
  BENCH_EXIT_OUTPUT = 4,     /* an output file cannot be written, a run's record could not be
                                written in full, or the output folder is locked by another
                                hugbench (bench_session_lock_dir: one writer at a time) */
  BENCH_EXIT_CAN = 5,        /* the CAN interface cannot be opened or used */
  BENCH_EXIT_INSTRUMENT = 6, /* the bench power supply cannot be reached or set up */
  BENCH_EXIT_CONTROLLER = 7, /* the controller failed the run: in lockstep it stopped answering
                                (--lockstep-timeout), its process ended by itself, or a second
                                sender is on the bus */
  BENCH_EXIT_REALTIME = 8,   /* a real-time run was not real time: its loop fell behind (more
                                overruns than --max-overruns, or a wake-up later than
                                --max-latency); the run went to its end, its verdict is error */
  BENCH_EXIT_SCHEDULER = 9,  /* campaign --slurm: Slurm is not reachable (no sbatch, or sbatch
                                 cannot reach the controller): nothing was submitted */
  BENCH_EXIT_SIGNAL = 128    /* + N: the run was interrupted by signal N (130 SIGINT, 143
                                SIGTERM) and cut short; run.json says "complete": false and the
                                summary says "interrupted" */
};

#endif
