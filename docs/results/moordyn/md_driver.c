/* Scratch driver for MoorDyn v2.7.1 (C API): one line from a coupled point 1 (end A, held) to a coupled
 * point 2 (end B). End B is moved: mode "none" (held), "sine" (amp*sin(2 pi f t), ramped
 * up over ramp_s) or "pulse" (amp*sin^2(pi t/tp) for
 * t < tp, held after). Writes CSV: t, the forces the line exerts on A and on B (returned by
 * MoorDyn_Step), and the
 * positions of the nodes listed after the options. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "MoorDyn2.h"

int main(int argc, char** argv) {
  if (argc < 12) {
    fprintf(stderr, "usage: md_driver input mode dirx diry dirz amp freq_or_tp ramp_s duration dt_out dt_step [nodes...]\n");
    return 2;
  }
  const char* input = argv[1];
  const char* mode = argv[2];
  const double dir[3] = {atof(argv[3]), atof(argv[4]), atof(argv[5])};
  const double amp = atof(argv[6]), f = atof(argv[7]), ramp_s = atof(argv[8]), duration = atof(argv[9]);
  const double dt_out = atof(argv[10]), dt_step = atof(argv[11]);
  const int first_node_arg = 12, node_count = argc - first_node_arg;
  MoorDyn sys = MoorDyn_Create(input);
  if (!sys) return 1;
  unsigned int ndof;
  MoorDyn_NCoupledDOF(sys, &ndof);
  if (ndof != 6) { fprintf(stderr, "expected 6 coupled dof, got %u\n", ndof); return 1; }
  MoorDynPoint b = MoorDyn_GetPoint(sys, 2);
  MoorDynPoint a = MoorDyn_GetPoint(sys, 1);
  double a0[3], b0[3];
  MoorDyn_GetPointPos(a, a0);
  MoorDyn_GetPointPos(b, b0);
  double x[6] = {a0[0], a0[1], a0[2], b0[0], b0[1], b0[2]}, xd[6] = {0}, force[6] = {0};
  if (MoorDyn_Init(sys, x, xd) != MOORDYN_SUCCESS) return 1;
  MoorDynLine line = MoorDyn_GetLine(sys, 1);
  printf("t_s,fa_x_n,fa_y_n,fa_z_n,fb_x_n,fb_y_n,fb_z_n");
  for (int k = 0; k < node_count; ++k) { const char* n = argv[first_node_arg + k]; printf(",n%s_x_m,n%s_y_m,n%s_z_m", n, n, n); }
  printf("\n");
  double t = 0.0;
  const long steps_per_out = lround(dt_out / dt_step);
  const long total = lround(duration / dt_step);
  for (long i = 0; i <= total; ++i) {
    if (i > 0) {
      const double t_next = i * dt_step;
      double s = 0.0, sd = 0.0;
      if (strcmp(mode, "sine") == 0) {
        /* amplitude ramped up by 0.5 (1 - cos(pi t / ramp)) over ramp_s, so that the start rings little */
        double r = 1.0, rd = 0.0;
        if (t_next < ramp_s) {
          r = 0.5 * (1 - cos(M_PI * t_next / ramp_s));
          rd = 0.5 * M_PI / ramp_s * sin(M_PI * t_next / ramp_s);
        }
        s = amp * r * sin(2 * M_PI * f * t_next);
        sd = amp * (rd * sin(2 * M_PI * f * t_next) + r * 2 * M_PI * f * cos(2 * M_PI * f * t_next));
      } else if (strcmp(mode, "pulse") == 0 && t_next < f) {
        s = amp * pow(sin(M_PI * t_next / f), 2);
        sd = amp * 2 * sin(M_PI * t_next / f) * cos(M_PI * t_next / f) * M_PI / f;
      }
      for (int j = 0; j < 3; ++j) { x[3 + j] = b0[j] + s * dir[j]; xd[3 + j] = sd * dir[j]; }
      double dt = dt_step;
      if (MoorDyn_Step(sys, x, xd, force, &t, &dt) != MOORDYN_SUCCESS) return 1;
    }
    if (i % steps_per_out == 0) {
      printf("%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", i * dt_step, force[0], force[1], force[2], force[3], force[4], force[5]);
      for (int k = 0; k < node_count; ++k) {
        double p[3];
        MoorDyn_GetLineNodePos(line, (unsigned)atoi(argv[first_node_arg + k]), p);
        printf(",%.9g,%.9g,%.9g", p[0], p[1], p[2]);
      }
      printf("\n");
    }
  }
  MoorDyn_Close(sys);
  return 0;
}
