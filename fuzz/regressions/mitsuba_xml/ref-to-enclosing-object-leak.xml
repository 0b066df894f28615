<scene version="3.0.0">

    <bsdf type="diffuse" id="box">
        e="
    <shape type="obj">
        <string name="filename" value="meshes/cbox_luminaire.obj"/>
   string name="filename" value="meshes/cbox_largebox.obj"/>
        <ref id="box"/>
    </shape>reflectance" value="800:0.78, 500:0.78, 600:0.78, 700:0.78"Üstridn</bsdf>

</scene>
