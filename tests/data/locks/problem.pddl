; the key to the vault lies in the shed, off every path between the hall and the vault
(define (problem locks-1) (:domain locks)
  (:objects robot1 - robot hall vault shed - room
            hall-door vault-door shed-door shelf-place - place shelf - receptacle key1 - key)
  (:init (at robot1 hall-door)
         (inroom hall-door hall) (door hall-door hall) (inroom vault-door vault) (door vault-door vault)
         (inroom shed-door shed) (door shed-door shed) (inroom shelf-place shed)
         (connected hall vault) (connected vault hall) (connected hall shed) (connected shed hall)
         (locked hall vault) (locked vault hall) (opens key1 hall vault)
         (near shelf shelf-place) (lies key1 shelf))
  (:goal (at robot1 vault-door)))
