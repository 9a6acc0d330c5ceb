# SPDX-License-Identifier: BSD-3-Clause
"""pvpython test of the algorithm and sampling-mode vocabulary across the plugin and the mapper.

The XML enumerations are generated from the core's table (TetSpanTypes.h), so:
- the "TetSpan Volume" properties offer the labels scripts use, with the core's values: every
  label set on the representation reaches the mapper as the entry's value, and the mapper's
  SetAlgorithm(const char*) / SetSamplingMode(const char*) give that value for the same label;
- the properties' help has a sentence for every entry, and none of the old hand-written text;
- the mapper takes names and keys too, reports an unknown word as an error without changing the
  setting, and PrintSelf lists every property.
"""
import os
import re

from paraview.simple import *  # noqa: F401,F403
from tetspan_pvtest import check, finish, import_wrapped_modules, parse_args  # noqa: E402

args = parse_args(__doc__)
import_wrapped_modules(args)
from tetspan.TetSpanRenderers import vtkTetSpanVolumeMapper  # noqa: E402

# What pvpython scripts and the examples type, in value order.
ALGORITHMS = ["Koyamada", "SBRC", "H-SBRC EA", "H-SBRC BBA", "Melting Cells", "Auto"]
SAMPLING = ["MidPoint", "Equidistant", "Exact"]

LoadPlugin(args.plugin, ns=globals())
reader = LegacyVTKReader(FileNames=[os.path.join(args.data, "tetraMesh.vtk")])
conn = TetrahedralConnectivity(Input=reader)
view = CreateView("RenderView")
view.ViewSize = [64, 64]
disp = Show(conn, view)
disp.SetRepresentationType("TetSpan Volume")
rep = disp.GetClientSideObject().GetActiveRepresentation()
mapper = rep.GetTetSpanMapper()


def enumeration(name):
    """(text, value) of the property's EnumerationDomain, and the property's help."""
    prop = disp.SMProxy.GetProperty(name)
    domain = prop.FindDomain("vtkSMEnumerationDomain")
    entries = [(domain.GetEntryText(i), domain.GetEntryValue(i))
               for i in range(domain.GetNumberOfEntries())]
    doc = prop.GetDocumentation().GetDescription() if prop.GetDocumentation() else ""
    return entries, " ".join(doc.split())


for prop, labels, setter, getter, default in (
        ("TetSpanAlgorithm", ALGORITHMS, "SetAlgorithm", "GetAlgorithm", "Koyamada"),
        ("TetSpanSamplingMode", SAMPLING, "SetSamplingMode", "GetSamplingMode", "Exact")):
    entries, doc = enumeration(prop)
    check([t for t, _ in entries] == labels, "%s offers %s (%s)" % (prop, labels, entries))
    check([v for _, v in entries] == list(range(len(labels))),
          "%s values are 0..%d" % (prop, len(labels) - 1))
    check(disp.GetPropertyValue(prop) == default, "%s default is %s (%s)"
          % (prop, default, disp.GetPropertyValue(prop)))
    for text, value in entries:
        disp.SetPropertyWithName(prop, text)
        Render(view)
        check(getattr(mapper, getter)() == value,
              "%s = '%s' reaches the mapper as %d" % (prop, text, value))
        probe = vtkTetSpanVolumeMapper()
        getattr(probe, setter)(text)
        check(getattr(probe, getter)() == value,
              "mapper.%s('%s') gives the XML's value %d" % (setter, text, value))
        check(("%s: " % text) in doc, "%s help has a sentence for '%s'" % (prop, text))
    disp.SetPropertyWithName(prop, default)

_, algorithm_doc = enumeration("TetSpanAlgorithm")
for stale in ("scanline-based", "hierarchical", "fall back", "not available"):
    check(stale not in algorithm_doc, "the algorithm help does not say '%s'" % stale)

# The mapper's string setters: name, key, label, any case; unknown words are errors.
m = vtkTetSpanVolumeMapper()
for word, value in (("HSBRC_BBA", 3), ("hsbrc-bba", 3), ("H-SBRC BBA", 3), ("melting cells", 4),
                    ("mc", 4), ("Auto", 5), ("sbrc", 1), ("Koyamada", 0)):
    m.SetAlgorithm(word)
    check(m.GetAlgorithm() == value, "SetAlgorithm('%s') == %d" % (word, value))
m.SetAlgorithm(2)
check(m.GetAlgorithmAsString() == "HSBRC_EA", "GetAlgorithmAsString() is the core's name (%s)"
      % m.GetAlgorithmAsString())
for word, value in (("midpoint", 0), ("Equidistant", 1), ("EXACT", 2)):
    m.SetSamplingMode(word)
    check(m.GetSamplingMode() == value, "SetSamplingMode('%s') == %d" % (word, value))

errors = []
tag = m.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
m.SetAlgorithm("hierarchical")
check(len(errors) == 1 and m.GetAlgorithm() == 2,
      "an unknown algorithm is an error and keeps the algorithm (%d errors)" % len(errors))
m.SetSamplingMode("trapezoid")
check(len(errors) == 2 and m.GetSamplingMode() == 2,
      "an unknown sampling mode is an error and keeps the mode (%d errors)" % len(errors))
m.RemoveObserver(tag)

text = str(m)
for name in ("Algorithm", "SamplingMode", "SampleDistance", "EarlyRayTerminationOpacity",
             "MeltingCellsSortedExternalCells", "HybridCostFile", "NumberOfThreads",
             "ImageSampleDistance", "ScanlineScreen", "TransferFunctionCacheSize",
             "IntermixIntersectingGeometry", "VTKPixelConvention", "ImageInUseSize",
             "Cropping", "CroppingBounds"):
    check(re.search(r"^\s*%s: " % name, text, re.M) is not None, "PrintSelf shows %s" % name)
check("HSBRC_EA" in text, "PrintSelf names the algorithm")

finish("TestPVTetSpanVocabulary")
