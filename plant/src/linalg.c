#include <math.h>

#include "plant_internal.h"

void la_quat_to_R(const double q[4], double R[3][3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  R[0][0] = 1 - 2 * (y * y + z * z);
  R[0][1] = 2 * (x * y - w * z);
  R[0][2] = 2 * (x * z + w * y);
  R[1][0] = 2 * (x * y + w * z);
  R[1][1] = 1 - 2 * (x * x + z * z);
  R[1][2] = 2 * (y * z - w * x);
  R[2][0] = 2 * (x * z - w * y);
  R[2][1] = 2 * (y * z + w * x);
  R[2][2] = 1 - 2 * (x * x + y * y);
}

int la_chol6(double (*A)[6]) {
  for (int j = 0; j < 6; j++) {
    double s = A[j][j];
    for (int k = 0; k < j; k++) s -= A[j][k] * A[j][k];
    if (!(s > 0.0)) return -1;
    double d = sqrt(s);
    A[j][j] = d;
    for (int i = j + 1; i < 6; i++) {
      double t = A[i][j];
      for (int k = 0; k < j; k++) t -= A[i][k] * A[j][k];
      A[i][j] = t / d;
    }
  }
  return 0;
}

void la_chol6_solve(const double L[6][6], const double b[6], double x[6]) {
  double y[6];
  for (int i = 0; i < 6; i++) {
    double s = b[i];
    for (int k = 0; k < i; k++) s -= L[i][k] * y[k];
    y[i] = s / L[i][i];
  }
  for (int i = 5; i >= 0; i--) {
    double s = y[i];
    for (int k = i + 1; k < 6; k++) s -= L[k][i] * x[k];
    x[i] = s / L[i][i];
  }
}

void plant_quat_from_euler(double roll, double pitch, double yaw, double q[4]) {
  double cr = cos(roll / 2), sr = sin(roll / 2);
  double cp = cos(pitch / 2), sp = sin(pitch / 2);
  double cy = cos(yaw / 2), sy = sin(yaw / 2);
  q[0] = cr * cp * cy + sr * sp * sy;
  q[1] = sr * cp * cy - cr * sp * sy;
  q[2] = cr * sp * cy + sr * cp * sy;
  q[3] = cr * cp * sy - sr * sp * cy;
}

void plant_euler_from_quat(const double q[4], double *roll, double *pitch, double *yaw) {
  double R[3][3];
  la_quat_to_R(q, R);
  double s = -R[2][0];
  if (s > 1.0) s = 1.0;
  if (s < -1.0) s = -1.0;
  *pitch = asin(s);
  *roll = atan2(R[2][1], R[2][2]);
  double y = atan2(R[1][0], R[0][0]);
  if (y < 0) y += 2 * PLANT_PI;
  *yaw = y;
}
