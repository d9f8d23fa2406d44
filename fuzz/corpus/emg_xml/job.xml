<emg>
  <input file="trial.c3d"/>
  <mvc file="mvc.c3d"/>
  <channel name="deltoid" type="surface" sources="DELT1,DELT2,DELT3"/>
  <channel name="supraspinatus" type="indwelling" sources="SUPSP"/>
  <options normalise="mvc" nyquist="error" band_low="20" band_high="500" envelope="4" mvc_window="0.5" out_rate="100"/>
  <output sto="envelopes.sto" svg="envelopes.svg"/>
</emg>
