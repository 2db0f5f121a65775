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

void la_quat_to_R_any(const double q[4], double R[3][3]) {
  double w = q[0], x = q[1], y = q[2], z = q[3];
  double s = 2.0 / (w * w + x * x + y * y + z * z);
  R[0][0] = 1 - s * (y * y + z * z);
  R[0][1] = s * (x * y - w * z);
  R[0][2] = s * (x * z + w * y);
  R[1][0] = s * (x * y + w * z);
  R[1][1] = 1 - s * (x * x + z * z);
  R[1][2] = s * (y * z - w * x);
  R[2][0] = s * (x * z - w * y);
  R[2][1] = s * (y * z + w * x);
  R[2][2] = 1 - s * (x * x + y * y);
}

int la_chol6(double (*A)[6]) {
  for (int j = 0; j < 6; j++) {
    double s = A[j][j];
    for (int k = 0; k < j; k++)
      s -= A[j][k] * A[j][k];
    if (!(s > 0.0)) return -1;
    double d = sqrt(s);
    A[j][j] = d;
    for (int i = j + 1; i < 6; i++) {
      double t = A[i][j];
      for (int k = 0; k < j; k++)
        t -= A[i][k] * A[j][k];
      A[i][j] = t / d;
    }
  }
  return 0;
}

void la_chol6_inverse(const double L[6][6], double Ainv[6][6]) {
  /* W = L^-1 (lower triangular), then A^-1 = W^T W */
  double W[6][6] = {{0}}, rd[6];
  for (int j = 0; j < 6; j++)
    rd[j] = 1.0 / L[j][j];
  for (int j = 0; j < 6; j++) {
    W[j][j] = rd[j];
    for (int i = j + 1; i < 6; i++) {
      double s = 0.0;
      for (int k = j; k < i; k++)
        s -= L[i][k] * W[k][j];
      W[i][j] = s * rd[i];
    }
  }
  for (int i = 0; i < 6; i++)
    for (int j = 0; j <= i; j++) {
      double s = 0.0;
      for (int k = i; k < 6; k++)
        s += W[k][i] * W[k][j];
      Ainv[i][j] = Ainv[j][i] = s;
    }
}

int la_inv6_spd_diag11(const double A[6][6], double Ainv[6][6]) {
  /* A = [D B; B^T C], D diagonal: with E = D^-1 B and the Schur complement
   * S = C - B^T E, A^-1 = [D^-1 + E S^-1 E^T, -E S^-1; -S^-1 E^T, S^-1]. */
  double dinv[3], E[3][3], S[3][3];
  for (int i = 0; i < 3; i++) {
    if (!(A[i][i] > 0.0)) return -1;
    dinv[i] = 1.0 / A[i][i];
  }
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      E[i][j] = A[i][3 + j] * dinv[i];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      S[i][j] =
          A[3 + i][3 + j] - (A[0][3 + i] * E[0][j] + A[1][3 + i] * E[1][j] + A[2][3 + i] * E[2][j]);
  /* S^-1 by cofactors; S is positive-definite when its leading minors are */
  double c00 = S[1][1] * S[2][2] - S[1][2] * S[2][1];
  double c01 = S[1][2] * S[2][0] - S[1][0] * S[2][2];
  double c02 = S[1][0] * S[2][1] - S[1][1] * S[2][0];
  double det = S[0][0] * c00 + S[0][1] * c01 + S[0][2] * c02;
  if (!(S[0][0] > 0.0) || !(S[0][0] * S[1][1] - S[0][1] * S[1][0] > 0.0) || !(det > 0.0)) return -1;
  double r = 1.0 / det, Si[3][3];
  Si[0][0] = c00 * r;
  Si[0][1] = Si[1][0] = c01 * r;
  Si[0][2] = Si[2][0] = c02 * r;
  Si[1][1] = (S[0][0] * S[2][2] - S[0][2] * S[2][0]) * r;
  Si[1][2] = Si[2][1] = (S[0][2] * S[1][0] - S[0][0] * S[1][2]) * r;
  Si[2][2] = (S[0][0] * S[1][1] - S[0][1] * S[1][0]) * r;
  double ES[3][3]; /* E S^-1 */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      ES[i][j] = E[i][0] * Si[0][j] + E[i][1] * Si[1][j] + E[i][2] * Si[2][j];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      Ainv[3 + i][3 + j] = Si[i][j];
      Ainv[i][3 + j] = Ainv[3 + j][i] = -ES[i][j];
      double t = ES[i][0] * E[j][0] + ES[i][1] * E[j][1] + ES[i][2] * E[j][2];
      Ainv[i][j] = i == j ? dinv[i] + t : t;
    }
  return 0;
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
