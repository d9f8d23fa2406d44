s -->
<cosim_model version="1" name="shoulder_r">
  <!-- BodyPartsposterilatral="(1 0t). -->
  <skeleton file="ýÿÿÿu_Shouloulder model (pyome -    #  shouldÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  1 Anoticecromioclavluÿÿÿÿÿÿ0  Ðß0 1  1 Acromioclavicular_r2 Acromiociavicular;_r3
                  shoulder_plane shoulder_e
 shoulder_rotatioÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociaviääääääääääääääääääääääääääääääcular_r3
        erior, +z superior [mm].
ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociavicular_r3
        erior, +z superior [mm].
       Op]nSim groundould: X aner_e
 shoulder_rotatioÿÿÿÿÿÿÿÿÿÿÿÿ 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiocior, +z superior [mm].
       Op]nSim ground: X aner_e
 shoulder_rotatioÿÿÿÿÿÿÿÿÿÿÿÿ 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociavicular_r3
      terior, Y up, Z rÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 AAnoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociavicular_r3
        erior, +z superior [mm].
       Op]nSim ground: X aner_e
 shoulder_rotatioÿÿÿÿÿÿÿÿÿÿÿÿ 1  1 Anoticecromioclvaluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿûÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociavicular_r3
      terior, Y up, Z rÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromioclavicular_r2 Acromiociavicular_r3
        erior, +z superior [mm].
ÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ¿ÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1ÿÿÿÿÿÿ 0 1  1 Anoticecromioclavluiacÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿÿ 0 1  Ù1 Acromiocler_plane shoulder_ele shoulder_rotation"/>
ÿÿÿÿÿ

  <notice>GeometT). DS3 pathdel,M ITA.)</notice>
</cosim_model>
