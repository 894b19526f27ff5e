/* flaptrim.h — the whole public API of libflaptrim in one include
 * (DESIGN.md): status codes, geometry and kinematics, the aerodynamic-model
 * contract and its models (QS, CFD, CFD levels, external solver), trim,
 * sweeps, coupling, studies (the [coupling] model, resumable coupling),
 * stability, optimisation, validation, the flat JSON entry layer, and the
 * output files (output sets, CSV tables, plots, sweep files, the validation
 * report). flaptrim/cfd_mpi.h is left out: it needs <mpi.h>; include it
 * yourself in an MPI program. So are the headers of JSON trees
 * (flaptrim/json_file.h, loads_io.h, results_json.h): they need cJSON's
 * include path (pkg-config --cflags flaptrim). */
#ifndef FLAPTRIM_H
#define FLAPTRIM_H

#include "flaptrim/status.h"

#include "flaptrim/flight.h"
#include "flaptrim/kinematics.h"
#include "flaptrim/vehicle.h"

#include "flaptrim/aero.h"
#include "flaptrim/qs.h"

#include "flaptrim/ns.h"
#include "flaptrim/cfd_domain.h"
#include "flaptrim/cfd_masks.h"
#include "flaptrim/ns_io.h"
#include "flaptrim/cfd_levels.h"
#include "flaptrim/cfd_model.h"
#include "flaptrim/external.h"
#include "flaptrim/richardson.h"

#include "flaptrim/trim.h"
#include "flaptrim/trim_options.h"
#include "flaptrim/trim_uncertainty.h"
#include "flaptrim/sweep.h"
#include "flaptrim/study.h"
#include "flaptrim/couple.h"
#include "flaptrim/stability.h"
#include "flaptrim/optimize.h"

#include "flaptrim/case.h"
#include "flaptrim/validate.h"
#include "flaptrim/capi.h"

#include "flaptrim/output.h"
#include "flaptrim/csv.h"
#include "flaptrim/plot.h"
#include "flaptrim/sweep_output.h"
#include "flaptrim/validate_report.h"

#endif
