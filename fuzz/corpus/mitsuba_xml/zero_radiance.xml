<scene version="3.0.0">
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 0, 3" target="0, 0, 0" up="0, 1, 0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="6"/></film>
  </sensor>
  <shape type="rectangle" id="floor"><bsdf type="diffuse"/></shape>
  <shape type="rectangle">
    <transform name="to_world"><scale value="0.25"/><rotate x="1" angle="180"/><translate z="1"/></transform>
    <emitter type="area"><spectrum name="radiance" value="0"/></emitter>
  </shape>
</scene>
