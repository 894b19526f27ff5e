/* io/loads_io.h — forwarding only: the header is public now (flaptrim/loads_io.h).
 * Remove once no file of src/cli includes this path. */
#include "flaptrim/loads_io.h"
