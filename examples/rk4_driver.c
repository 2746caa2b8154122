/* Runs the RK4 step exported by `hoistcable export` (a stiff basis, reduced to its lowest
   frozen modes) over a trip, as a controller would: the step's inputs come on stdin and the
   state after every step goes to stdout, as doubles.

   Build: gcc -O2 -DHEADER='"hoistcable_prototype_n22_layered_m12.h"' rk4_driver.c \
              hoistcable_prototype_n22_layered_m12.c -o rk4_driver -lm
*/
#include <stdio.h>
#include <stdlib.h>
#include HEADER
/* reads: steps, h, the state (2m doubles), then per step the 3 x 3 motion (column-major);
   writes the state after every step */
int main(void) {
  long long steps; double h; casadi_int sz_arg, sz_res, sz_iw, sz_w;
  if (fread(&steps, sizeof steps, 1, stdin) != 1 || fread(&h, sizeof h, 1, stdin) != 1) return 1;
  rk4_step_work(&sz_arg, &sz_res, &sz_iw, &sz_w);
  casadi_int nx = rk4_step_sparsity_out(0)[0];
  double *x = malloc(nx * sizeof(double)), *next = malloc(nx * sizeof(double));
  double motion[9], *w = malloc((sz_w + 1) * sizeof(double));
  casadi_int *iw = malloc((sz_iw + 1) * sizeof(casadi_int));
  const double **arg = malloc((sz_arg + 3) * sizeof(double *));
  double **res = malloc((sz_res + 1) * sizeof(double *));
  if (fread(x, sizeof(double), nx, stdin) != (size_t)nx) return 1;
  for (long long k = 0; k < steps; k++) {
    if (fread(motion, sizeof(double), 9, stdin) != 9) return 1;
    arg[0] = x; arg[1] = motion; arg[2] = &h; res[0] = next;
    if (rk4_step(arg, res, iw, w, 0)) return 2;
    for (casadi_int i = 0; i < nx; i++) x[i] = next[i];
    fwrite(x, sizeof(double), nx, stdout);
  }
  return 0;
}
