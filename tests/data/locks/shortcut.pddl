; the key to the short way lies beside the robot; without it the way round is one step longer
(define (problem locks-2) (:domain locks)
  (:objects robot1 - robot hall c1 c2 c3 vault - room
            hall-door c1-door c2-door c3-door vault-door - place shelf - receptacle key1 - key)
  (:init (at robot1 hall-door)
         (inroom hall-door hall) (door hall-door hall) (inroom c1-door c1) (door c1-door c1)
         (inroom c2-door c2) (door c2-door c2) (inroom c3-door c3) (door c3-door c3)
         (inroom vault-door vault) (door vault-door vault)
         (connected hall c1) (connected c1 hall) (connected c1 c2) (connected c2 c1)
         (connected c2 c3) (connected c3 c2) (connected c3 vault) (connected vault c3)
         (connected hall vault) (connected vault hall) (locked hall vault) (locked vault hall)
         (opens key1 hall vault) (near shelf hall-door) (lies key1 shelf))
  (:goal (at robot1 vault-door)))
