C     SUBROUTINE LAW -- proportional control of an unstable first-order plant.
      SUBROUTINE LAW
      U=GP*(YC-Y)
      RETURN
      END
