C     SUBROUTINE LAW -- proportional control of a lightly damped mode.
      SUBROUTINE LAW
      U=GP*(YC-Y)
      RETURN
      END
