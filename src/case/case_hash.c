/* Identity of a case for resuming a CFD run (flaptrim/case.h:
 * ft_case_run_hash), from the key table so that a key added later is part
 * of it unless it is listed here as run control. */
#include <stdio.h>
#include <string.h>

#include "case/case_keys.h"
#include "flaptrim/case.h"
#include "io/hash.h"

/* Sections that never shape a CFD run. */
static const char *const skipped_sections[] = {"qs", "trim", "coupling", "output"};

/* [cfd] keys that control the run or its output, not its trajectory. */
/* how long, where and how fast a run goes, not what it computes */
static const char *const skipped_cfd[] = {
    "threads",          "min_cycles",    "max_cycles", "periodic_tol", "checkpoint_path",
    "checkpoint_every", "stop_after_steps", "inflow_planes", "warm_start", "warm_min_cycles",
    "fft_plan"};

static int listed(const char *s, const char *const *list, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (strcmp(s, list[i]) == 0)
            return 1;
    return 0;
}

static int skipped(const ft_case_key *k)
{
    if (listed(k->info.section, skipped_sections,
               sizeof skipped_sections / sizeof *skipped_sections))
        return 1;
    return strcmp(k->info.section, "cfd") == 0 &&
           listed(k->info.key, skipped_cfd, sizeof skipped_cfd / sizeof *skipped_cfd);
}

/* "section.key[wing]=value\n" into the hash. */
static uint64_t add_line(uint64_t h, const ft_case_key *k, int wing, const char *value)
{
    char line[FT_PATH_MAX + 256];
    int n = snprintf(line, sizeof line, "%s.%s[%d]=%s\n", k->info.section, k->info.key, wing,
                     value);
    if (n < 0)
        return h;
    return ft_ckpt_hash(h, line, (size_t)n < sizeof line ? (size_t)n : sizeof line - 1);
}

uint64_t ft_case_run_hash(const ft_case *c)
{
    uint64_t h = FT_CKPT_HASH_INIT;
    for (int i = 0; i < ft_case_keys_size(); i++) {
        const ft_case_key *k = ft_case_keys_at(i);
        if (skipped(k))
            continue;
        const int wings = k->scope == FT_SCOPE_WING ? FT_NWINGS : 1;
        for (int w = 0; w < wings; w++) {
            const char *base = k->scope == FT_SCOPE_WING ? (const char *)&c->kinematics.wing[w]
                                                         : (const char *)c;
            const void *field = base + k->offset;
            char value[FT_PATH_MAX + 64];
            value[0] = '\0';
            switch (k->type) {
            case FT_KEY_NUMBER:
                snprintf(value, sizeof value, "%.17g", *(const double *)field);
                break;
            case FT_KEY_INTEGER:
            case FT_KEY_BOOL:
                snprintf(value, sizeof value, "%d", *(const int *)field);
                break;
            case FT_KEY_ENUM:
                snprintf(value, sizeof value, "%d", k->get_enum(field));
                break;
            case FT_KEY_STRING:
                snprintf(value, sizeof value, "%s", (const char *)field);
                break;
            case FT_KEY_LIST: {
                size_t used = 0;
                for (int j = 0; j < k->capacity && used < sizeof value; j++) {
                    int n = snprintf(value + used, sizeof value - used, "%.17g,",
                                     ((const double *)field)[j]);
                    if (n < 0)
                        break;
                    used += (size_t)n;
                }
                break;
            }
            case FT_KEY_NAMES:
                snprintf(value, sizeof value, "%d", c->trim.n_vars);
                break;
            }
            h = add_line(h, k, w, value);
        }
    }
    return h;
}
