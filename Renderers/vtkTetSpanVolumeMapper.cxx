#include "vtkTetSpanVolumeMapper.h"
#include "vtkObjectFactory.h"
vtkStandardNewMacro(vtkTetSpanVolumeMapper);
