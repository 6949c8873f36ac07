/* Compiled by tests/fmi_header.rs: the generated header redeclares every
   function of the official FMI 2.0 headers, so a signature that drifts from
   the standard is a compile error. */
#include "fmi2Functions.h"
#include "ActiveArm.h"
