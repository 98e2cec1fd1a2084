"""person_follower: person following with target recovery by online trajectory prediction."""
