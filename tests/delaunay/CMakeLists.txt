# tests for delaunay
