C     SUBROUTINE PI -- a proportional-plus-integral controller with the
C     integral taken by Euler's rule (a running sum of ERR*DT).  YC and
C     Y are the inputs; U is the output.  Names starting I-N are
C     INTEGER in FORTRAN, so the gains are GP and GI.
      SUBROUTINE PI
      ERR=YC-Y
      XI=XI+DT*ERR
      U=GP*ERR+GI*XI
      RETURN
      END
