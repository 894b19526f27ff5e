/* io/json.h — forwarding only: the header is public now (flaptrim/json_file.h).
 * Remove once no file of src/cli includes this path. */
#include "flaptrim/json_file.h"
