<scene version="3.0.0">
  <texture type="bitmap" id="t">
    <ref name="x" id="b"/>
  </texture>
  <bsdf type="diffuse" id="b">
    <ref name="reflectance" id="t"/>
  </bsdf>
  <ref id="nowhere"/>
</scene>
