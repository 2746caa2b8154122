/* Runs the rope-sway monitor's step exported by `hoistcable monitor --export DIR` as a
   controller would, one call per sample: the inputs come on stdin and the state and its
   covariance after every step go to stdout, as doubles.

   Build: gcc -O2 monitor_driver.c DIR/hoistcable_monitor.c -I DIR -o monitor_driver -lm
*/
#include <stdio.h>
#include <stdlib.h>
#include "hoistcable_monitor.h"
/* reads: steps, n, k (as doubles), the state (n), the covariance (n x n, column-major), then
   per step the measurement (k), available (k), the car's (l, l_dot, l_ddot) and dt;
   writes the state and the covariance after every step */
int main(void) {
  double head[3];
  if (fread(head, sizeof(double), 3, stdin) != 3) return 1;
  long steps = (long)head[0];
  int n = (int)head[1], k = (int)head[2];
  double *x = malloc(n * sizeof(double)), *P = malloc(n * n * sizeof(double));
  double *z = malloc((k + 1) * sizeof(double)), *a = malloc((k + 1) * sizeof(double));
  double car[3], dt;
  if (fread(x, sizeof(double), n, stdin) != (size_t)n) return 1;
  if (fread(P, sizeof(double), n * n, stdin) != (size_t)(n * n)) return 1;
  for (long s = 0; s < steps; s++) {
    if (fread(z, sizeof(double), k, stdin) != (size_t)k) return 1;
    if (fread(a, sizeof(double), k, stdin) != (size_t)k) return 1;
    if (fread(car, sizeof(double), 3, stdin) != 3 || fread(&dt, sizeof dt, 1, stdin) != 1) return 1;
    if (hoistcable_monitor_step(x, P, z, a, car, dt)) return 2;
    fwrite(x, sizeof(double), n, stdout);
    fwrite(P, sizeof(double), n * n, stdout);
  }
  return 0;
}
