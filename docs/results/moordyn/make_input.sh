#!/bin/sh
# make_input.sh NAME DIAM_M MASSDEN_KG_PER_M EA_N BA CD SPAN_M HEIGHT_M L0_M NSEG DTM_S
# One line in air: end A fixed at (0, 0, -100), end B coupled at (SPAN, 0, -100 + HEIGHT); water density 1.2
# kg/m^3 (air), no added mass, no axial drag, sea bed 900 m below the cable.
name=$1 diam=$2 massden=$3 ea=$4 ba=$5 cd=$6 span=$7 height=$8 l0=$9 nseg=${10} dtm=${11}
zb=$(echo "-100 + $height" | bc -l)
cat <<END
--------------------- MoorDyn Input File ------------------------------------
$name cable in air
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m     EA         BA/-zeta    EI         Cd     Ca     CdAx    CaAx
(name)     (m)     (kg/m)     (N)        (N-s/-)     (N-m^2)    (-)    (-)    (-)     (-)
cable      $diam   $massden   $ea        $ba         0          $cd    0.0    0.0     0.0
---------------------- POINT PROPERTIES --------------------------------
ID    Type      X       Y       Z       Mass   Volume  CdA    Ca
(#)   (-)       (m)     (m)     (m)     (kg)   (m^3)   (m^2)  (-)
1     Coupled   0       0       -100    0      0       0      0
2     Coupled   $span   0       $zb     0      0       0      0
---------------------- LINES ----------------------------------------
ID   LineType   AttachA  AttachB  UnstrLen  NumSegs  LineOutputs
(#)   (name)     (#)      (#)       (m)       (-)     (-)
1     cable      1        2         $l0       $nseg   -
---------------------- OPTIONS -----------------------------------------
1             writeLog
$dtm          dtM
9.81          g
1.2           WtrDnsty
1000          WtrDpth
0             kBot
0             cBot
1.0           dtIC
200.0         TmaxIC
1.0           CdScaleIC
1e-9          threshIC
1             disableOutput
---------------------- OUTPUTS -----------------------------------------
------------------------- need this line --------------------------------------
END
