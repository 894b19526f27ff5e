/* OpenMP wait policy: passive unless the user chose (wait_policy.h).
 *
 * Why: with libgomp's default an idle worker spins for up to 300000
 * iterations before it sleeps. On a machine where other processes run,
 * the spinning workers take the cores the working ones need: a 64^3 step
 * at cfd.threads = 2 was 2.5-6x slower than on one thread. Passive workers
 * sleep at once (a futex), which costs a wake-up per parallel region and
 * nothing else; measured in bench/threads_under_load.sh. */
#define _POSIX_C_SOURCE 200809L

#include <stdlib.h>
#include <unistd.h>

#include "wait_policy.h"

void cli_wait_policy(char **argv)
{
#ifdef FT_CLI_OPENMP
    if (getenv("OMP_WAIT_POLICY") || !argv || !argv[0])
        return;
    if (setenv("OMP_WAIT_POLICY", "passive", 1) != 0)
        return;
    execv("/proc/self/exe", argv);
    /* exec failed (no /proc): the variable stays set for child
     * processes, and this run keeps libgomp's default */
#else
    (void)argv;
#endif
}
