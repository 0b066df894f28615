#!/usr/bin/env bash
# Tries the command line on malformed inputs and prints the markdown table of docs/robustness.md:
# input, exit status, first line of stderr. Usage: fuzz/bad_inputs.sh BUILD_DIR
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
cli=$(cd "${1:-$here/build}" && pwd)/apps/psdr-restir
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
good='{"camera":{"eye":[0,0,3],"target":[0,0,0],"fov_y_deg":40,"width":8,"height":8},
 "materials":{"w":{"type":"diffuse","albedo":[0.5,0.5,0.5]}},
 "shapes":[{"name":"floor","type":"rectangle","size":[2,2],"material":"w"},
  {"name":"light","type":"rectangle","size":[0.5,0.5],"emitter":{"radiance":[5,5,5]},
   "transform":{"translate":[0,0,1],"rotate":{"axis":[1,0,0],"angle_deg":180}}}]}'
scene() { python3 -c "import json,sys; s=json.loads(sys.argv[1]); exec(sys.argv[2]); print(json.dumps(s))" "$good" "$1" > "$2"; }
row() {  # description, then the command's arguments
  local what=$1; shift
  local err status
  err=$("$cli" "$@" 2>&1 >/dev/null | grep -v '^\[' | head -n 1); status=$?
  "$cli" "$@" >/dev/null 2>&1; status=$?
  err=${err//$work\//}
  printf '| %s | %s | %s |\n' "$what" "$status" "${err//|/\\|}"
}
echo '| input | exit | message |'
echo '|---|---|---|'
printf '%s' "$good" | head -c 120 > truncated.json;                row "truncated scene JSON" render truncated.json -o o.exr
printf '' > empty.json;                                            row "empty file" render empty.json -o o.exr
scene 's["camera"]["width"]="64"' t1.json;                         row "wrong type: width as a string" render t1.json -o o.exr
scene 's["camera"]["width"]=0' t2.json;                            row "out of range: width 0" render t2.json -o o.exr
scene 's["camera"]["width"]=20000' t3.json;                        row "out of range: width 20000" render t3.json -o o.exr
scene 's["camera"]["fov_y_deg"]=180' t4.json;                      row "out of range: fov 180" render t4.json -o o.exr
scene 's["shapes"][1]["emitter"]["radiance"]=[-1,0,0]' t5.json;    row "negative radiance" render t5.json -o o.exr
scene 's["shapes"][1]["emitter"]["radiance"]=[1e39,0,0]' t6.json;  row "radiance beyond float range" render t6.json -o o.exr
scene 's["shapes"][1]["emitter"]["radiance"]=[1,1]' t7.json;       row "radiance with 2 components" render t7.json -o o.exr
scene 's["shapes"][0]["radience"]=1' t8.json;                      row "unknown field (typo)" render t8.json -o o.exr
scene 's["shapes"][0]["material"]="nope"' t9.json;                 row "unknown material" render t9.json -o o.exr
scene 's["shapes"][0]["type"]="torus"' t10.json;                   row "unknown shape type" render t10.json -o o.exr
scene 's["shapes"][1]["name"]="floor"' t11.json;                   row "duplicate shape name" render t11.json -o o.exr
scene 's["shapes"][0]={"type":"mesh","file":"missing.obj","material":"w"}' t12.json; row "missing mesh file" render t12.json -o o.exr
scene 's["materials"]["w"]["albedo"]={"texture":"missing.png"}' t13.json;         row "missing texture" render t13.json -o o.exr
printf 'v 0 0 0\nv 1 0 0\nf 1 2 3\n' > badindex.obj
scene 's["shapes"][0]={"type":"mesh","file":"badindex.obj","material":"w"}' t14.json; row "OBJ face with a missing vertex" render t14.json -o o.exr
printf '# nothing\n' > empty.obj
scene 's["shapes"][0]={"type":"mesh","file":"empty.obj","material":"w"}' t15.json;  row "empty mesh" render t15.json -o o.exr
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 -1 0\nf 1 2 3\nf 1 2 4\nf 1 2 5\n' > nonmanifold.obj
scene 's["shapes"][0]={"type":"mesh","file":"nonmanifold.obj","material":"w"}' t16.json; row "non-manifold mesh (3 faces on an edge)" render t16.json -o o.exr
printf 'v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n' > nan.obj
scene 's["shapes"][0]={"type":"mesh","file":"nan.obj","material":"w"}' t17.json;   row "NaN vertex coordinate" render t17.json -o o.exr
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n' > trunc.ply
scene 's["shapes"][0]={"type":"mesh","file":"trunc.ply","material":"w"}' t18.json; row "truncated PLY header" render t18.json -o o.exr
printf 'glTF\x02\x00\x00\x00' > trunc.glb;                         row "truncated GLB" render trunc.glb -o o.exr
printf '<scene version="3.0.0"><shape type="obj">' > trunc.xml;    row "truncated Mitsuba XML" render trunc.xml -o o.exr
printf '<scene version="3.0.0"><shape type="obj"><ref id="nope"/></shape></scene>' > ref.xml; row "Mitsuba reference to an unknown id" render ref.xml -o o.exr
mkfifo fifo.png; scene 's["materials"]["w"]["albedo"]={"texture":"fifo.png"}' t19.json; row "FIFO as a texture" render t19.json -o o.exr
scene 's["envmap"]={"file":"/dev/zero"}' t20.json;                row "/dev/zero as an environment map" render t20.json -o o.exr
printf '<scene version="3.0.0"><include filename="/dev/zero"/></scene>' > inc.xml; row "Mitsuba include of /dev/zero" render inc.xml -o o.exr
printf '<scene version="3.0.0"><shape type="cube"><bsdf type="diffuse"><spectrum name="reflectance" filename="/dev/zero"/></bsdf></shape></scene>' > spd.xml
row "Mitsuba spectrum file /dev/zero" render spd.xml -o o.exr
printf '#!/bin/sh\ntrap "" XFSZ; ulimit -f 1; exec "%s" "$@"\n' "$cli" > limited; chmod +x limited
real_cli=$cli; cli=./limited; scene 's["camera"]["width"]=96; s["camera"]["height"]=64' big.json
row "PNG write cut short (full disk; here a 1 KiB file size limit)" render big.json -o o.png --spp 1 --method pt
cli=$real_cli
scene 's["shapes"][1]["transform"]["translate"]=[0,1e20,1]' t21.json; row "translate [0, 1e20, 1]" render t21.json -o o.exr
scene 's["shapes"][1]["transform"]["scale"]=1e20' t22.json;       row "scale 1e20" render t22.json -o o.exr
python3 -c "import json,sys; g=json.load(open(sys.argv[1])); g.setdefault('materials',[{}])[0]['emissiveFactor']=[1,1,1]; [p.update(material=0) for m in g['meshes'] for p in m['primitives']]; g['nodes'][1]['scale']=[0,0,0]; print(json.dumps(g))" "$here/fuzz/corpus/gltf/Cameras.gltf" > flatcam.gltf
row "glTF camera node with scale [0, 0, 0]" render flatcam.gltf -o o.exr
python3 -c "import sys; t=open(sys.argv[1]).read(); print(t[:t.rindex('}')] + ',\"extras\":' + '[' * 100000 + ']' * 100000 + '}')" "$here/fuzz/corpus/gltf/Box.gltf" > deep.gltf
row "glTF extras nested 100,000 deep" render deep.gltf -o o.exr
python3 -c "print('<scene version=\"3.0.0\">\n<shape type=\"cube\">' + '<bsdf type=\"twosided\">' * 10000 + '</bsdf>' * 10000 + '</shape></scene>')" > deep.xml
row "Mitsuba XML nested 10,000 deep" render deep.xml -o o.exr
scene 'pass' ok.json
scene 's["camera"]["width"]=16384; s["camera"]["height"]=16384' huge.json
row "16384² film, ReSTIR, --spp 1024 (store of 2.7e11 reservoirs)" render huge.json -o o.exr --spp 1024 --method restir --frames 2
scene 's["shapes"][1]["emitter"]["radiance"]=[0,0,0]' dark.json;  row "zero radiance (a dark scene: black image)" render dark.json -o dark.exr --spp 1
row "--animate radiance below zero" render ok.json -o o.exr --frames 3 --animate light.radiance.r:-3
row "unknown --method" render t1.json -o o.exr --method mlt
row "unknown output extension" render ok.json -o o.bmp
row "output directory missing" render ok.json -o nodir/o.exr
row "grad: unknown parameter" grad ok.json --param nope.albedo -o d.exr
row "grad: component out of range" grad ok.json --param w.albedo.w -o d.exr
printf '%s' "$good" | sed 's/"width":8,/"width":8,"width":16,/' > dupkey.json; row "duplicate JSON key" render dupkey.json -o o.exr
printf '<scene version="3.0.0"><shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1e39"/></emitter></shape></scene>' > big.xml
row "Mitsuba radiance beyond float range" render big.xml -o o.exr
oiiotool --pattern constant:color=0.5,-0.25,0.5 2x2 3 -d float -o neg.exr >/dev/null 2>&1
scene 's["materials"]["w"]["albedo"]={"texture":"neg.exr"}' t19.json; row "negative EXR texel as albedo" render t19.json -o o.exr
scene 's["shapes"].append({"name":"box","type":"cube","size":1,"material":"w","transform":{"translate":[1e6,0,0]}})' farbox.json
row "a box at translate 1e6 beside the scene (warning, renders)" render farbox.json -o o.exr --spp 1
scene 's["camera"]["eye"]=[0,0,1e6+3]; s["shapes"][0]["transform"]={"translate":[0,0,1e6]}; s["shapes"][1]["transform"]["translate"]=[0,0,1e6+1]' far.json
row "the scene moved to z = 1e6 (warning, renders)" render far.json -o o.exr --spp 1
scene 's["shapes"][0]["size"]=[1e6,1e6]' wide.json; row "1e6 × 1e6 floor under a small light (warning, renders)" render wide.json -o o.exr --spp 1
row "--stats equal to -o" render ok.json -o o.exr --stats o.exr
row "--spp 2.5" render ok.json -o o.exr --spp 2.5
row "--threads -1" render ok.json -o o.exr --threads -1
row "--radius nan" render ok.json -o o.exr --radius nan
row "grad --fd nan" grad ok.json --param light.radiance.g -o d.exr --fd nan
row "grad --scale 0" grad ok.json --param light.radiance.g -o d.png --scale 0
row "grad --scale -1" grad ok.json --param light.radiance.g -o d.png --scale -1
row "grad --scale nan" grad ok.json --param light.radiance.g -o d.png --scale nan
row "grad --colormap rainbow" grad ok.json --param light.radiance.g -o d.png --colormap rainbow
row "misspelt option" render ok.json -o o.exr --sppp 4
row "misspelt command" rendr ok.json -o o.exr
row "grad: misspelt shape" grad ok.json --param lihgt.translate.x -o d.exr
row "grad: w is not a component" grad ok.json --param light.translate.w -o d.exr
ln -s loop.json loop.json; row "symbolic link loop" render loop.json -o o.exr
row "--resolution 0x5" render ok.json -o o.exr --resolution 0x5
row "--resolution abc" render ok.json -o o.exr --resolution abc
printf '<scene version="3.0.0"><default name="res" value="8"/><sensor type="perspective"><film type="hdrfilm"><integer name="width" value="$res"/><integer name="height" value="$res"/></film></sensor><shape type="rectangle"><emitter type="area"><rgb name="radiance" value="1"/></emitter></shape></scene>' > defs.xml
row "-D of a name the XML file does not declare" render defs.xml -o o.exr -D spp=4
row "-D on a JSON scene" render ok.json -o o.exr -D res=4
row "-D without a value" render defs.xml -o o.exr -D res
row "--seed -1" render ok.json -o o.exr --seed -1
row "--target-visibility 2" render ok.json -o o.exr --target-visibility 2
head -c 200 "$here/data/assets/gltf/BoxTextured/glTF/CesiumLogoFlat.png" > cut.png
scene 's["materials"]["w"]["albedo"]={"texture":"cut.png"}' cutpng.json; row "PNG texture cut short (no libpng line before ours)" render cutpng.json -o o.exr
row "--animate with one frame (warning, renders)" render ok.json -o o.exr --spp 1 --animate light.translate.z:0.1
row "--candidates with --method pt (warning, renders)" render ok.json -o o.exr --spp 1 --method pt --candidates 4
row "grad --terms primary for a texture (warning: a zero image)" grad ok.json --param w.albedo.r -o d.exr --spp 1 --terms primary
scene 's["shapes"][1]["transform"]={"translate":[0,2,0.5],"rotate":{"axis":[1,0,0],"angle_deg":-90}}' away.json
row "the only emitter faces away from the view (warning, renders black)" render away.json -o o.exr --spp 1
mkdir -p opt; cp ok.json opt/scene.json; "$cli" render ok.json -o opt/view0.exr --spp 4 >/dev/null 2>&1
printf '{"scene":"scene.json","targets":["view0.exr"],"parameters":[{"name":"%s","lr":0.01}],"iterations":2}' light.radiance > opt/c.json
printf '{"scene":"scene.json","targets":["view0.exr"],"parameters":[{"name":"%s","lr":0.01}],"iterations":2}' light.translate.x > opt/sel.json
row "optimize: component selector" optimize opt/sel.json -o out
row "optimize: -o is the config's directory" optimize opt/c.json -o opt --overwrite
"$cli" optimize opt/c.json -o out >/dev/null 2>&1
row "optimize: non-empty -o without --resume" optimize opt/c.json -o out
printf 'x' > out/notes.txt; row "optimize --overwrite over foreign files" optimize opt/c.json -o out --overwrite; rm out/notes.txt
printf '{"camera":{"eye":[0,0,3],"target":[0,0,0],"fov_y_deg":40,"width":8,"height":8},"materials":{"w":{"type":"diffuse","albedo":[0.5,0.5,0.5]}},"shapes":[{"name":"floor","type":"rectangle","size":[2,2],"material":"w"},{"name":"light","type":"rectangle","size":[0.5,0.5],"emitter":{"radiance":[6,5,5]},"transform":{"translate":[0,0,1],"rotate":{"axis":[1,0,0],"angle_deg":180}}}]}' > opt/scene.json
row "optimize --resume after the scene changed" optimize opt/c.json -o out --resume
cp ok.json opt/scene.json
python3 -c "import sys; b=bytearray(open('out/checkpoint.cbor','rb').read()); b[len(b)//2]^=16; open('out/checkpoint.cbor','wb').write(b)"
row "optimize --resume from a checkpoint with a flipped bit" optimize opt/c.json -o out --resume
