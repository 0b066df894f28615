<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0,0,3" target="0,0,0" up="0,1,0"/></transform>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film></sensor>
  <shape type="rectangle"><bsdf type="diffuse"/></shape>
  <shape type="rectangle"><transform name="to_world"><translate z="1"/><rotate x="1" angle="180"/></transform>
    <emitter type="area"><rgb name="radiance" value="1e39"/></emitter></shape>
</scene>
