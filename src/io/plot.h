/* io/plot.h — forwarding only: the header is public now (flaptrim/plot.h).
 * Remove once no file of src/cli includes this path. */
#include "flaptrim/plot.h"
