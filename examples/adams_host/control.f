C     SUBROUTINE LAW -- proportional control of the simulated plant.
      SUBROUTINE LAW
      U=GP*(XC-X)
      RETURN
      END
