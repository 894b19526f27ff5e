/* capi/capi_private.h — private: what the C entry layer's files share. */
#ifndef FT_CAPI_PRIVATE_H
#define FT_CAPI_PRIVATE_H

#include <cJSON.h>

#include "flaptrim/aero.h"
#include "flaptrim/capi.h"
#include "flaptrim/case.h"

struct ft_capi_case {
    ft_case c;
};

/* Every run's check of its arguments: *json = NULL first; 0 (with
 * FT_EINVAL in `err`, naming function `fn`) when `c` or `json` is NULL. */
int ft_capi_args_ok(const ft_capi_case *c, char **json, const char *fn, ft_error *err);

/* Print `o` compactly into *json (numbers "%.17g", so they read back
 * exactly; caller frees with ft_capi_free) and delete `o`; a NULL `o` (an
 * allocation that failed while building it) is FT_ENOMEM. `what` names the
 * result in the message. */
ft_status ft_capi_emit(cJSON *o, const char *what, char **json, ft_error *err);

/* The keys of the qs/trim summary (summary.json, flaptrim/loads_io.h:
 * ft_write_cycle_outputs) for one evaluated cycle of case `c`, plus
 * `history_key` with the CSV's columns.
 * NULL on allocation failure. */
cJSON *ft_capi_cycle_json(const char *command, const ft_case *c, const ft_vehicle *v,
                          const ft_cycle_loads *loads, const char *history_key);

/* `o` with `member` added as `name`; when either is NULL (an allocation
 * failed) both are deleted and the result is NULL. */
cJSON *ft_capi_with(cJSON *o, const char *name, cJSON *member);

/* `extra`'s members moved after `summary`'s (trim.json: the cycle summary,
 * then the trim's own keys); deletes `extra`. NULL if either is NULL. */
cJSON *ft_capi_merge(cJSON *summary, cJSON *extra);

/* One QS cycle of case `c` (its kinematics and flight) into a new *loads;
 * the model is created into *m when *m is NULL. */
ft_status ft_capi_qs_cycle(const ft_case *c, ft_vehicle *v, ft_aero_model **m,
                           ft_cycle_loads **loads, ft_error *err);

#endif
