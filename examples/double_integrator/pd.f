C     SUBROUTINE PD -- proportional plus backward-difference derivative.
      SUBROUTINE PD
      E=YC-Y
      U=GP*E+GD*(E-EP)/DT
      EP=E
      RETURN
      END
