/* io/results_json.h — forwarding only: the header is public now (flaptrim/results_json.h).
 * Remove once no file of src/cli includes this path. */
#include "flaptrim/results_json.h"
