<?xml version="1.0"?>
<!-- An activation sweep at three muscle lengths on the isometric block (active_block.xml):
     5 activations x 3 stretches = 15 cases, about 1 s each.
       build/cosim sweep examples/sweep/activation_sweep.xml --out DIR
       mpirun -np 2 build/cosim sweep examples/sweep/activation_sweep.xml --out DIR
       build/cosim sweep examples/sweep/activation_sweep.xml --out DIR --slurm   (then DIR/submit.sh)
     DIR/summary.csv: per case the activation, the end displacement, the exit status, the passive
     force (t = 0.5 s, before activation), the total force at the end and the number of time steps. -->
<cosim_sweep version="1" name="activation_sweep">
  <base file="active_block.xml"/>
  <parameters combine="grid">
    <parameter name="stretch_mm" path="boundary/prescribed[@node_set='zmax']/@scale" values="-2 0 2"/>
    <parameter name="activation" path="activation/@scale" from="0" to="1" count="5"/>
  </parameters>
  <run threads="1"/>
  <outputs>
    <output name="passive_Fz_N" file="reactions_zmax.csv" column="Fz" where="time=0.5"/>
    <output name="total_Fz_N" file="reactions_zmax.csv" column="Fz" row="last"/>
    <output name="steps" file="summary.txt" after="completed:"/>
  </outputs>
</cosim_sweep>
