name: atlas-stack-free-m6-n16
description: best of 8 starts of layout-opt optimize (ipopt, seed 3964924996)
source: layout-opt optimize, problem atlas-stack-free-m6-n16
status: optimised
size: 0.03
meta:
  board:
    units:
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: lower top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
    - level: upper top
accelerometers:
- {name: A1, position: [-0.03, 0.02, -0.01], axis: [0.854072957178919, 0.289456582354064, -0.432173889479178]}
- {name: A2, position: [-0.03, 0.02, -0.01], axis: [-0.604571723266847, -0.69274118073198, -0.393195483117771]}
- {name: A3, position: [-0.03, -0.02, -0.01], axis: [0.713104655165867, -0.659478815873512, 0.237843314379112]}
- {name: A4, position: [0.03, -0.02, -0.01], axis: [-0.361792025415413, -0.716444657369892, 0.596501117578124]}
- {name: A5, position: [0.03, -0.02, -0.01], axis: [-0.799838154761938, -0.204800324670692, -0.564194783033127]}
- {name: A6, position: [0.03, 0.02, -0.01], axis: [0.233770973358115, 0.515971798077855, 0.824089943879614]}
- {name: A7, position: [-0.03, -0.02, -0.01], axis: [0.35979707098847, -0.711770160959308, 0.603265534964561]}
- {name: A8, position: [0.03, -0.02, -0.01], axis: [0.558302256806446, 0.725777091733084, -0.401928106954835]}
- {name: A9, position: [-0.03, 0.02, -0.01], axis: [0.463257729042974, -0.268714217254876, -0.844502780295628]}
- {name: A10, position: [-0.03, 0.02, 0.01], axis: [0.22808309646519, -0.529689725531021, 0.816949751070238]}
- {name: A11, position: [0.03, 0.02, 0.01], axis: [0.624579556724855, -0.711618323742635, 0.321713752635952]}
- {name: A12, position: [0.03, -0.02, 0.01], axis: [0.257312539352693, -0.502325844791448, -0.825505301464762]}
- {name: A13, position: [-0.03, -0.02, 0.01], axis: [-0.331862922722253, -0.485019593677317, -0.809087754369904]}
- {name: A14, position: [-0.03, -0.02, 0.01], axis: [-0.106149125678602, 0.709681808297601, 0.696479787279657]}
- {name: A15, position: [0.03, 0.02, 0.01], axis: [-0.121192126254757, -0.552348314839684, 0.824756817266528]}
- {name: A16, position: [0.03, 0.02, 0.01], axis: [0.849034156763272, -0.276779301110811, -0.450038019644887]}
