/* case/case_keys.h — the table of case-file keys (private to libflaptrim,
 * also read by the CLI's `keys` command and by the tests).
 *
 * One const entry per key says everything about it: where it lives in
 * ft_case, how its text is parsed, its allowed range, default and doc. The
 * file reader (case.c) only finds entries and reports errors with their
 * location; turning text into a stored value happens here, in
 * ft_case_key_apply, so --set and the file share one validation.
 */
#ifndef FT_CASE_CASE_KEYS_H
#define FT_CASE_CASE_KEYS_H

#include <stddef.h>

#include "core/option_check.h"
#include "core/units.h"
#include "flaptrim/case.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    FT_KEY_NUMBER,  /* double of dimension `dim`                                 */
    FT_KEY_INTEGER, /* int                                                       */
    FT_KEY_BOOL,    /* int, 0 or 1: true/false yes/no on/off 1/0                 */
    FT_KEY_ENUM,    /* one of n_choices names, stored by put_enum                */
    FT_KEY_STRING,  /* char[capacity]; one pair of surrounding quotes is removed */
    FT_KEY_LIST,    /* 1..capacity numbers of dimension `dim`, stored by put_list */
    FT_KEY_NAMES    /* exactly `capacity` distinct choice names, by put_names    */
} ft_key_type;

typedef enum {
    FT_SCOPE_CASE, /* `offset` is into ft_case                                */
    FT_SCOPE_WING  /* `offset` is into ft_wing_motion: [kinematics] sets both
                      wings, [kinematics.right] / [kinematics.left] one       */
} ft_key_scope;

/* Bounds flags FT_LO_OPEN, FT_HI_OPEN: core/option_check.h. */

/* Which wings a per-wing key is applied to (bit i: wing i of ft_wing_side). */
enum { FT_WINGS_RIGHT = 1, FT_WINGS_LEFT = 2, FT_WINGS_BOTH = 3 };

typedef struct ft_case_key {
    ft_case_key_info info; /* section is "kinematics" for per-wing keys        */
    ft_key_type type;
    ft_key_scope scope;
    ft_dimension dim;      /* numbers and lists                                */
    size_t offset;
    int capacity;          /* lists: most elements; names: exact count;
                              strings: buffer size                             */
    double min, max;       /* SI; numbers, integers and every list element     */
    unsigned open;         /* FT_LO_OPEN | FT_HI_OPEN                          */
    int n_choices;                       /* enums and names                    */
    const char *(*choice)(int i);        /* name of choice i                   */
    void (*put_enum)(void *field, int value);
    int (*get_enum)(const void *field);
    /* Lists: `base` is the ft_case or ft_wing_motion of the scope. */
    void (*put_list)(void *base, size_t offset, const double *v, int n);
    void (*put_names)(ft_case *c, const int *choices, int n);
} ft_case_key;

/* The table, in documentation order. */
int ft_case_keys_size(void);
const ft_case_key *ft_case_keys_at(int i); /* NULL if out of range */

/* `c` with every key at its default (the entries' default_text) and every
 * field no key sets at zero: the home of the defaults behind ft_case_default
 * and the modules' *_options_default, which add the fields no key sets. */
void ft_case_keys_defaults(ft_case *c);

/* Sections a case file may contain, in the order they are applied. */
int ft_case_section_count(void);
const char *ft_case_section_at(int i);
int ft_case_section_known(const char *section);
/* FT_WINGS_* for "kinematics", "kinematics.right", "kinematics.left";
 * 0 for any other section. */
int ft_case_section_wings(const char *section);

/* Entry for `key` as written in `section` (per-wing keys are found in all
 * three kinematics sections; "frequency" only in [kinematics]). NULL if the
 * key does not exist there. */
const ft_case_key *ft_case_key_find(const char *section, const char *key);

/* Parse `text`, check it and store it into `c` (per-wing keys into the
 * wings in `wings`; ignored otherwise). FT_EPARSE, FT_EUNIT or FT_ERANGE
 * with `why` saying what was expected; on failure `c` is unchanged. */
ft_status ft_case_key_apply(const ft_case_key *k, const char *text, int wings, ft_case *c,
                            char *why, size_t why_len);

/* Numeric value (SI) of a number, integer or bool key for wing `wing`.
 * FT_EINVAL for other key types. */
ft_status ft_case_key_number(const ft_case_key *k, const ft_case *c, ft_wing_side wing,
                             double *value);

#ifdef __cplusplus
}
#endif
#endif
