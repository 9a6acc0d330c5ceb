// placeholder while the mapper is written
#ifndef vtkTetSpanVolumeMapper_h
#define vtkTetSpanVolumeMapper_h
#include "TetSpanRenderersModule.h"
#include "vtkUnstructuredGridVolumeMapper.h"
class TETSPANRENDERERS_EXPORT vtkTetSpanVolumeMapper : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkTetSpanVolumeMapper* New();
  vtkTypeMacro(vtkTetSpanVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void Render(vtkRenderer*, vtkVolume*) override {}
protected:
  vtkTetSpanVolumeMapper() = default;
  ~vtkTetSpanVolumeMapper() override = default;
private:
  vtkTetSpanVolumeMapper(const vtkTetSpanVolumeMapper&) = delete;
  void operator=(const vtkTetSpanVolumeMapper&) = delete;
};
#endif
