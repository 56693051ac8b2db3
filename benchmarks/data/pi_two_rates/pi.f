C     SUBROUTINE PI of examples/pi_euler, its error taken from the I/O
C     front end's sample YS: a proportional-plus-integral controller with
C     the integral taken by Euler's rule.  Names starting I-N are INTEGER
C     in FORTRAN, so the gains are GP and GI.
      SUBROUTINE PI
      ERR=YC-YS
      XI=XI+DT*ERR
      U=GP*ERR+GI*XI
      RETURN
      END
