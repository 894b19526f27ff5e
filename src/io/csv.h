/* io/csv.h — forwarding only: the header is public now (flaptrim/csv.h).
 * Remove once no file of src/cli includes this path. */
#include "flaptrim/csv.h"
