/* libmarschner: light scattering from human hair fibers (Marschner et al. 2003).
 * The one header to include; each concept has its own header beside it. */
#ifndef MARSCHNER_H
#define MARSCHNER_H

#include "version.h"
#include "result.h"
#include "params.h"
#include "model.h"
#include "eval.h"
#include "gradient.h"
#include "plan.h"
#include "table.h"
#include "sample.h"

#endif /* MARSCHNER_H */
