// costa/deformable/elements/hex8_1pt.cpp — non-template helpers of the 8-node hexahedron.
#include "deformable/elements/hex8_1pt.h"

namespace costa::fe::hex8 {

namespace {
void gather(const double* x, const int* nodes, double xe[3][8]) {
  for (int I = 0; I < 8; ++I)
    for (int i = 0; i < 3; ++i) xe[i][I] = x[3 * nodes[I] + i];
}
}  // namespace

double referenceVolume(const double* X, const int* nodes) {
  double xe[3][8], b[3][8];
  gather(X, nodes, xe);
  volumeGradient(xe, b);
  return volumeFromGradient(xe, b);
}

void referenceGradient(const double* X, const int* nodes, double* b0) {
  double xe[3][8], b[3][8];
  gather(X, nodes, xe);
  volumeGradient(xe, b);
  for (int i = 0; i < 3; ++i)
    for (int I = 0; I < 8; ++I) b0[8 * i + I] = b[i][I];
}

double characteristicLength(const double* x, const int* nodes, bool faceArea) {
  double xe[3][8], b[3][8];
  gather(x, nodes, xe);
  volumeGradient(xe, b);
  return characteristicLength(xe, b, volumeFromGradient(xe, b), faceArea);
}

}  // namespace costa::fe::hex8
