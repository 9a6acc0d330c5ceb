# SPDX-License-Identifier: BSD-3-Clause
"""Set-up of the XML-playback GUI test TestGUIXMLTetSpanVolume.xml: run by
`paraview --script=<this file> --test-script=TestGUIXMLTetSpanVolume.xml ...` before the playback.
It only opens the Blunt Fin with ParaView's Plot3D reader (whose binary-file options cannot be
reached through the file dialog alone); everything TetSpan does happens in the XML events.

Environment: TETSPAN_DATA (the Testing/Data folder)."""
import os

from paraview.simple import GetActiveViewOrCreate, PLOT3DReader, SetActiveSource, Show

data = os.environ["TETSPAN_DATA"]
reader = PLOT3DReader(registrationName="bluntfin",
                      FileName=os.path.join(data, "bluntfinxyz.bin"),
                      QFileName=[os.path.join(data, "bluntfinq.bin")], AutoDetectFormat=0,
                      BinaryFile=1, MultiGrid=0, HasByteCount=0, ByteOrder="BigEndian",
                      IBlanking=0, ForceRead=1)
view = GetActiveViewOrCreate("RenderView")
view.OrientationAxesVisibility = 0
Show(reader, view)
SetActiveSource(reader)
