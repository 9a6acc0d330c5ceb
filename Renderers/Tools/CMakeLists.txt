# tools added with the renderer
