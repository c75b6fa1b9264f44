/* dustgas.h: the public API of dustgas, a toolkit for size-polydisperse dust in a
 * molecular gas (Osinsky, Bodrova, Brilliantov, "Size-polydisperse dust in molecular gas:
 * Energy equipartition versus non-equipartition"; equation labels below are the paper's).
 *
 * Units. The kinetic theory and the DSMC work in reduced units: k_B = 1, masses in units of
 * the scene's m1, lengths in units of sigma1, temperatures in units chosen by the user (T_g is
 * given in them). Disk scenes and the SI estimator convert to these units before calling the
 * theory (dg_disk_reduce, disk.h; the SI physics is si.h).
 *
 * Errors. Functions return a DG_* status (0 = success). A failing function stores a message
 * with dg_error_set(); the command line prints dg_error_message() and exits with the status:
 * DG_EINPUT (2) bad input, DG_EFAIL (1) a run that failed. Nothing in the library calls exit().
 * GSL's error handler is off from the start of any program linked with the library (error.c):
 * GSL's failures come back as status codes, which the library turns into messages.
 *
 * Verbs. dg_X_create(struct dg_X *x, ...) fills a struct the caller holds, dg_X_new(struct
 * dg_X **x, ...) allocates one; dg_X_free releases either. dg_X_open / dg_X_close: files.
 */
#ifndef DUSTGAS_H
#define DUSTGAS_H

/* One header a module, prefix = module = file (dg_scene_* in scene.h and scene.c, ...). */
#include "error.h"
#include "version.h"
#include "wall.h"
#include "lex.h"
#include "scene.h"
#include "mixture.h"
#include "restitution.h"
#include "cooling.h"
#include "steady.h"
#include "kinetics.h"
#include "sonine.h"
#include "output.h"

#endif
