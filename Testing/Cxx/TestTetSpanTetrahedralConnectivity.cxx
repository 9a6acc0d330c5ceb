int TestTetSpanTetrahedralConnectivity(int, char*[]) { return 1; }
