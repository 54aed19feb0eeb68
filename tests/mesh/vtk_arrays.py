"""Reads meshes with VTK (Debian's python3-vtk9), an independent reader, and prints what it found as one JSON object:
per file its point and cell counts, the points, and every point and cell array by name.

Usage: python3 vtk_arrays.py FILE...  (.vtp through vtkXMLPolyDataReader, .ply through vtkPLYReader)
"""
import json
import sys

from vtkmodules.vtkIOPLY import vtkPLYReader
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader


def arrays(data):
    out = {}
    for i in range(data.GetNumberOfArrays()):
        a = data.GetArray(i)
        n, c = a.GetNumberOfTuples(), a.GetNumberOfComponents()
        out[a.GetName()] = [a.GetComponent(t, k) for t in range(n) for k in range(c)] if c > 1 else [
            a.GetValue(t) for t in range(n)]
    return out


def main():
    result = {}
    for path in sys.argv[1:]:
        reader = vtkXMLPolyDataReader() if path.endswith(".vtp") else vtkPLYReader()
        reader.SetFileName(path)
        reader.Update()
        poly = reader.GetOutput()
        pts = poly.GetPoints()
        result[path] = {
            "points": poly.GetNumberOfPoints(),
            "cells": poly.GetNumberOfCells(),
            "xyz": [list(pts.GetPoint(i)) for i in range(poly.GetNumberOfPoints())] if pts else [],
            "point_arrays": arrays(poly.GetPointData()),
            "cell_arrays": arrays(poly.GetCellData()),
        }
    json.dump(result, sys.stdout)


if __name__ == "__main__":
    main()
