/* flaptrim/case.h — case files: the one place that knows the INI format.
 *
 * A case file is INI with sections [vehicle] [wing] [body] [kinematics]
 * [kinematics.right] [kinematics.left] [flight] [air] [qs] [trim] [cfd]
 * [output].
 * Dimensional values carry units ("3 mm", "1.11 mg", "200 Hz", "40 deg");
 * dimensionless ones are plain numbers. Every key is described once in a
 * table (src/case/case_keys.c) that parses, checks the range and stores it;
 * docs/case-file.md is generated from that table (`flaptrim keys`).
 */
#ifndef FLAPTRIM_CASE_H
#define FLAPTRIM_CASE_H

#include <stdint.h>

#include "flaptrim/cfd_levels.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/couple.h"
#include "flaptrim/flight.h"
#include "flaptrim/kinematics.h"
#include "flaptrim/output.h"
#include "flaptrim/qs.h"
#include "flaptrim/status.h"
#include "flaptrim/trim_options.h"
#include "flaptrim/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif


typedef struct {
    char directory[FT_PATH_MAX]; /* default output directory ("out") */
    int plots;                   /* write PNG plots                   */
} ft_output_options;

/* Where each key's value came from, so that a check across keys can name
 * the line of the key it blames. One slot per key of the key table and per
 * section it was written in (0: its own section or [kinematics]; 1:
 * [kinematics.right]; 2: [kinematics.left]): the line in `source` (> 0),
 * FT_FROM_SET for a --set override, FT_FROM_OTHER for a value read from
 * `other` (a trim.json given with --kinematics), 0 for a default. */
enum { FT_CASE_KEYS_CAP = 160, FT_FROM_SET = -1, FT_FROM_OTHER = -2 };
typedef struct {
    int line[FT_CASE_KEYS_CAP][3];
    char other[FT_PATH_MAX];
} ft_case_origin;

typedef struct {
    char source[FT_PATH_MAX]; /* path of the file read ("" for defaults only) */
    ft_case_origin origin;    /* where each key was set (messages only)       */
    ft_vehicle_spec vehicle;
    ft_kinematics kinematics;
    ft_flight flight;
    ft_qs_options qs;
    ft_trim_options trim;
    ft_cfd_options cfd; /* progress and memory_limit are set by the caller */
    ft_cfd_levels_options cfd_levels; /* [cfd] levels, level_ratio, eta_rule */
    ft_coupling_options coupling;
    ft_output_options output;
} ft_case;

/* All defaults (the baseline vehicle of docs/case-file.md): every key's
 * default text in the key table, read as if written in a case file. */
void ft_case_default(ft_case *c);

/* Read `path`, then apply the overrides ("section.key=value", same
 * validation as the file, applied after it). Unknown keys, duplicate keys,
 * missing or wrong units, non-finite or out-of-range values fail with
 * FT_EKEY / FT_EPARSE / FT_EUNIT / FT_ERANGE and a message naming the file,
 * line and key ("--set" instead of a file for overrides). On failure `out`
 * is left unchanged. */
ft_status ft_case_load(const char *path, const char *const *overrides, int n_overrides,
                       ft_case *out, ft_error *err);

/* Apply one "section.key=value" assignment to `c` (as --set does). On
 * failure `c` is unchanged. */
ft_status ft_case_set(ft_case *c, const char *assignment, ft_error *err);

/* Apply "section.key=value" to `c` as a value read from `file` (not the
 * case file; e.g. a trim.json given with --kinematics): the validation of
 * the case file, with a failure naming `file` and `where` (the place in
 * that file, e.g. a JSON key); later cross-key checks that blame this key
 * name `file`. No cross-key check here: call ft_case_check after the last
 * value. On failure `c` is unchanged. */
ft_status ft_case_set_from(ft_case *c, const char *assignment, const char *file,
                           const char *where, ft_error *err);

/* Value of a numeric key in SI units (angles in radians), e.g.
 * "flight.speed"; kinematics keys report the right wing. */
ft_status ft_case_get_number(const ft_case *c, const char *section_key, double *value,
                             ft_error *err);

/* Cross-key checks after all values are read (e.g. root offset < length,
 * phi_max + |phi_off| <= limit), then every module's *_options_check on its
 * options, each refusal blamed on its key. Called by ft_case_load and
 * ft_case_set. */
ft_status ft_case_check(const ft_case *c, ft_error *err);

/* An error about the case that blames one of `keys` ("a|b|c", e.g.
 * "cfd.nx|cfd.ny|cfd.nz"): the first of them that was set is named with
 * where it was set ("FILE:LINE: section.key: why", "--set section.key: why",
 * or the --kinematics file); if none was set, the first, with the case file.
 * Returns `code`. */
ft_status ft_case_blame(const ft_case *c, ft_status code, const char *keys, ft_error *err,
                        const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Identity of the case for resuming a CFD run (ft_cfd_options.case_hash):
 * 64-bit FNV-1a of "section.key=value" lines (values as stored, %.17g) of
 * every key that shapes the run — [vehicle] [wing] [body] [kinematics]
 * (both wings) [flight] [air] and [cfd] — except what only controls the
 * run or its output: cfd.threads, min_cycles, max_cycles, periodic_tol,
 * checkpoint_path, checkpoint_every, stop_after_steps, inflow_planes, and
 * the [qs] [trim] [coupling] [output] sections. */
uint64_t ft_case_run_hash(const ft_case *c);

/* Description of every key, for docs and --help. */
typedef struct {
    const char *section;      /* "wing"                       */
    const char *key;          /* "length"                     */
    const char *unit;         /* "m" (SI unit) or "-" or ""   */
    const char *example;      /* "3 mm"                       */
    const char *default_text; /* "3 mm"                       */
    const char *range_text;   /* "(0, 1 m]"                   */
    const char *doc;          /* one sentence                 */
} ft_case_key_info;

int ft_case_key_count(void);
const ft_case_key_info *ft_case_key_at(int i);

/* Description of "section.key" ([kinematics.right] and [kinematics.left]
 * keys are those of [kinematics]); NULL if there is no such key. */
const ft_case_key_info *ft_case_key_lookup(const char *section_key);

#ifdef __cplusplus
}
#endif
#endif
